"""Executing plans: the core's controllers (Chapter 5 and the baselines)
closing the loop around an independent plant (MuJoCo), one controller per
robot, every robot at once, with payloads the controllers are not told of.

Units: SI and radians (m, rad, s, kg, N m); errors are reported in mm and
deg where a key says so.

The entry point :func:`simulate` takes any set of timed plans
(:class:`ArmPlan`: joint arrays at period T, base pose, wrist-sphere radius,
start time), so resolved plans from the conflict-resolution stage can be fed
as they are. The controller is called every servo period T on the measured
q, qd; MuJoCo steps finer (1 ms by default) in between.
"""

from armduet.control.cases import CASES, SENSOR_NOISE, TARGET_DEG, TARGET_MM, case_table
from armduet.control.plans import ArmPlan, plans_from_workcell, thesis_line_plan, turn_plan
from armduet.control.results import baseline_ratios, describe_runs, ratio_lines, write_outputs
from armduet.control.scenario_run import (
    JUDGED_CONTROLLERS,
    executed_whole_arm_clearance,
    link_tracking_error,
    run_scenario,
)
from armduet.control.simulation import (
    CONTROLLERS,
    RobotRun,
    Simulation,
    clearance,
    make_controller,
    simulate,
)

__all__ = [
    "CASES",
    "CONTROLLERS",
    "JUDGED_CONTROLLERS",
    "SENSOR_NOISE",
    "TARGET_DEG",
    "TARGET_MM",
    "ArmPlan",
    "RobotRun",
    "Simulation",
    "baseline_ratios",
    "case_table",
    "clearance",
    "describe_runs",
    "executed_whole_arm_clearance",
    "link_tracking_error",
    "make_controller",
    "plans_from_workcell",
    "ratio_lines",
    "run_scenario",
    "simulate",
    "thesis_line_plan",
    "turn_plan",
    "write_outputs",
]
