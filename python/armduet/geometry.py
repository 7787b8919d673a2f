"""Whole arms, tools and fixed obstacles in a workcell.

The thesis models each robot by one sphere about the wrist (Section 2.4) and
lists whole-arm models as future research (Section 7.2). A workcell's
``collision`` mode chooses:

- ``"whole_arm"`` (the default for new cells): every robot is a capsule per
  link (its model's capsules, or capsules given in the scenario), plus a
  tool or workpiece at the hand; the cell may hold fixed obstacles (boxes,
  spheres, capsules, half-spaces) in the world frame. Every check asks the
  core's exact capsule distances (:func:`armduet._core.detect_swept_whole_arm`:
  the conservative swept check between servo instants).
- ``"wrist_sphere"``: the thesis's model exactly (one sphere per robot).

Units: m, s, rad; obstacles and base poses in the world frame, capsules in
their link frames, tools in the hand frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet import _core
from armduet.core_types import ObstacleSpec, SweptWholeArm

if TYPE_CHECKING:
    from armduet.workcell import TimedPlan

__all__ = [
    "COLLISION_MODES",
    "WHOLE_ARM_CLEARANCE",
    "Obstacle",
    "Tool",
    "arm_geometry",
    "whole_arm_check",
]

#: The required clearance (m) of a whole-arm cell whose scenario gives no
#: ``[resolve].clearance``: 5 mm. Derived from the tracking the adaptive
#: controller (Chapter 5) shows on the built-in two-robot scenarios: every
#: executed clearance is at least the planned one less the two robots' link
#: tracking errors (the largest displacement of any capsule end point from
#: its planned place, :func:`armduet.control.link_tracking_error`; a capsule
#: distance is 1-Lipschitz in its end points). Measured 2026-12-17 on MuJoCo
#: (``armduet simulate``'s defaults: an unknown 2.5 kg payload from t = 0,
#: 10 ms servo period) over the ten built-in two-robot scenarios (the
#: wrist-sphere ones measured on their whole arms): one robot's worst link
#: tracking error is 0.63 mm (ur5e_kr6_table; 0.58 mm on table_fixture's
#: PUMAs with the tool), the worst sum over the two robots of one scenario
#: 1.03 mm. 5 mm is 4.8 times that sum and 4 times twice the worst single
#: error; it also covers computed torque's worst sum, 2.92 mm (1.84 mm for
#: one robot), reported beside it. With the payload picked up mid-move
#: (0.8 s) or joint sensor noise (1e-5 rad, 1e-3 rad/s) the worst sum is
#: 1.18 mm (4.3x). tests/test_executed_clearance.py repeats the measurement
#: (the extra cases with ARMDUET_EXECUTED_FULL=1) and asserts the margin
#: (>= 3.5x). The thesis's
#: wrist-sphere scenarios keep their 1 mm (Section 2.4's results unchanged).
WHOLE_ARM_CLEARANCE = 0.005

#: The collision models a workcell may use.
COLLISION_MODES = ("whole_arm", "wrist_sphere")

OBSTACLE_TYPES = ("box", "sphere", "capsule", "half_space")


@dataclass
class Tool:
    """A tool or workpiece at the hand (hand frame, m): a capsule from ``a``
    to ``b`` (a sphere when ``a`` equals ``b``) of ``radius``."""

    a: NDArray[np.float64]
    b: NDArray[np.float64]
    radius: float

    def describe(self) -> dict[str, Any]:
        return {"a_m": self.a.tolist(), "b_m": self.b.tolist(), "radius_m": self.radius, "frame": "hand"}


@dataclass
class Obstacle:
    """A fixed obstacle in the world frame (m): ``kind`` one of ``box``
    (``position``, ``rotation`` (3, 3), ``half_extents``), ``sphere``
    (``centre``, ``radius``), ``capsule`` (``a``, ``b``, ``radius``) or
    ``half_space`` (the solid {x : normal . x <= offset}: ``normal`` unit,
    ``offset``)."""

    name: str
    kind: str
    params: dict[str, Any] = field(default_factory=dict)

    def to_core(self) -> ObstacleSpec:
        """The dict :func:`armduet._core.arm_obstacle_distance` and the swept checks read."""
        p = self.params
        if self.kind == "box":
            pose = np.eye(4)
            pose[:3, :3] = p["rotation"]
            pose[:3, 3] = p["position"]
            return {"type": "box", "pose": pose, "half_extents": np.asarray(p["half_extents"], float)}
        if self.kind == "sphere":
            return {"type": "sphere", "centre": np.asarray(p["centre"], float), "radius": float(p["radius"])}
        if self.kind == "capsule":
            return {
                "type": "capsule",
                "a": np.asarray(p["a"], float),
                "b": np.asarray(p["b"], float),
                "radius": float(p["radius"]),
            }
        return {"type": "half_space", "normal": np.asarray(p["normal"], float), "offset": float(p["offset"])}

    def describe(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "type": self.kind, "units": "m, world frame"}
        for k, v in self.params.items():
            out[k] = np.asarray(v).tolist() if isinstance(v, np.ndarray) else v
        return out


def model_capsules(model: armduet.Arm) -> list[dict[str, Any]]:
    """The capsules an arm's data give (link frames, m), as part dicts; the
    PUMA 560's from :meth:`armduet._core.ArmGeometry.puma560` (fitted to the
    Robotics Toolbox meshes) with its base column."""
    caps = model.describe().get("capsules") or []
    return [
        {"kind": "link", "frame": int(c["link"]), "a": c["a"], "b": c["b"], "radius": c["radius"]}
        for c in caps
    ]


def arm_geometry(
    model: armduet.Arm, capsules: list[dict[str, Any]] | None = None, tool: Tool | None = None
) -> _core.ArmGeometry:
    """An arm's whole geometry: ``capsules`` (part dicts {frame, a, b,
    radius}, link frames, m) when given, else the model's own (the PUMA
    560's fitted capsules and base column), and the ``tool`` at the hand.
    Raises :class:`ValueError` when there are none."""
    if capsules:
        geometry = _core.ArmGeometry(capsules)
    elif model.key == "puma560":
        geometry = _core.ArmGeometry.puma560().with_part(_core.ArmGeometry.puma560_pedestal())
    else:
        parts = model_capsules(model)
        if not parts:
            raise ValueError(
                f"arm {model.key!r} carries no collision capsules; give them in the scenario "
                '(capsules = [{ link = 1, a = [...], b = [...], radius = ... }, ...]) or use collision = "wrist_sphere"'
            )
        geometry = _core.ArmGeometry(parts)
    if tool is not None:
        geometry = geometry.with_tool_capsule(tool.a, tool.b, tool.radius)
    return geometry


def whole_arm_check(
    a: TimedPlan,
    b: TimedPlan | None,
    obstacles: list[Obstacle] | None = None,
    clearance: float = 0.0,
) -> SweptWholeArm:
    """The core's whole-arm swept check of plan ``a`` against plan ``b`` (if
    any) and against the fixed ``obstacles``, with ``clearance`` (m)
    required: every pair of capsules at every instant of the common grid and
    a proven bound between instants. Returns {"pair": ..., "obstacles": ...}
    as :func:`armduet._core.detect_swept_whole_arm` does, obstacle names
    filled in."""
    qa = a.joints()
    kwargs: dict[str, Any] = {
        "period": a.period,
        "base_a": a.robot.placement.base_matrix,
        "start_a": a.start,
        "qd_a": qa[1],
        "qdd_a": qa[2],
        "jerk_a": qa[3],
        "clearance": clearance,
    }
    if b is not None:
        qb = b.joints()
        kwargs.update(
            arm_b=b.robot.placement.arm,
            geometry_b=b.robot.collision_geometry(),
            q_b=qb[0],
            base_b=b.robot.placement.base_matrix,
            start_b=b.start,
            qd_b=qb[1],
            qdd_b=qb[2],
            jerk_b=qb[3],
        )
    if obstacles:
        kwargs["obstacles"] = [o.to_core() for o in obstacles]
    out = _core.detect_swept_whole_arm(a.robot.placement.arm, a.robot.collision_geometry(), qa[0], **kwargs)
    if out["obstacles"] is not None and obstacles:
        o = out["obstacles"]
        o["closest_names"] = (o["closest_names"][0], obstacles[o["closest"][1]].name)
        for c in o["contacts"]:
            c["second_name"] = obstacles[c["second"]].name
    return out
