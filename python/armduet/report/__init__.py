"""The armduet report: one self-contained HTML file with the thesis's
figures and tables beside ours and an interactive 3D view of the workcell.

- :class:`Report`: the builder (sections, figures, tables, the 3D view).
- :mod:`armduet.report.scene`: the 3D view's data (DH link points, spheres).
- :mod:`armduet.report.sections`: ready-made sections (trajectories, maps,
  location tables, resolutions); :mod:`armduet.report.thesis_tables`: the
  thesis's tables beside ours.
- :func:`write_scenario_report` (:mod:`armduet.report.scenario`), which
  ``armduet report`` runs.
"""

from armduet.report.builder import Report
from armduet.report.markup import format_value
from armduet.report.scenario import scenario_report, write_scenario_report
from armduet.report.scene import Scene, SceneRun, link_points, run_from_plans, scene_from_plans
from armduet.report.sections import joint_series_figure

__all__ = [
    "Report",
    "Scene",
    "SceneRun",
    "format_value",
    "joint_series_figure",
    "link_points",
    "run_from_plans",
    "scenario_report",
    "scene_from_plans",
    "write_scenario_report",
]
