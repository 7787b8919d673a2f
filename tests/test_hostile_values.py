"""Regression tests of the hostile-input families 10-11 (bad values silently accepted, untyped Python errors), one per family, with the
family's own examples. How commands are run and what every refused case is
checked for: :mod:`hostile_blocks`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hostile_blocks import END, START, refused

import armduet
from armduet import cli, scenario

# ----------------------------------------------------------------------------- 10. bad values silently accepted


@pytest.mark.parametrize(
    "argv, words",
    [
        (["line", "--start", *START, "--end", *END, "--payload", "nan"], ["--payload", "nan"]),
        (["line", "--start", *START, "--end", *END, "--payload", "-5"], ["--payload", "-5"]),
        (["check", "t.csv", "--payload", "nan"], ["--payload"]),
        (["check", "t.csv", "--period", "0"], ["--period", "> 0"]),
        (["simulate", "two_pumas_apart", "--payload", "-5"], ["--payload"]),
        (["simulate", "two_pumas_apart", "--pick-time", "nan"], ["--pick-time", "nan"]),
        (["simulate", "two_pumas_apart", "--noise", "inf", "0"], ["--noise"]),
    ],
)
def test_family10_bad_option_values_are_refused(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    argv: list[str],
    words: list[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as ex:
        cli.main(argv)
    err = capsys.readouterr().err
    assert ex.value.code == 2 and len(err.strip().splitlines()) == 1, err
    for w in words:
        assert w in err
    assert list(tmp_path.iterdir()) == []


def test_family10_a_robot_mapped_against_itself(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    refused(
        capsys, ["map", "two_pumas_table", "--moving", "robot1", "--other", "robot1"], "two different robots"
    )
    refused(
        capsys,
        ["report", "two_pumas_table", "--moving", "robot1", "--other", "robot1"],
        "two different robots",
    )


def test_family10_no_infinity_or_nan_in_json_or_csv(tmp_path: Path) -> None:
    from armduet import outputs

    for bad in (float("inf"), float("nan"), np.float64("-inf")):
        with pytest.raises(armduet.OutputError, match=r"runs\[0\].clearance"):
            outputs.write_json(tmp_path / "s.json", {"runs": [{"clearance": bad}]})
        with pytest.raises(armduet.OutputError, match="row 2, column b"):
            outputs.write_csv(tmp_path / "s.csv", ["a", "b"], [[1.0, 2.0], [3.0, bad]])
    assert list(tmp_path.iterdir()) == []


def test_family10_mujoco_log_stays_out_of_the_working_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from armduet.mujoco_plant import MujocoPlant

    monkeypatch.chdir(tmp_path)
    plant = MujocoPlant()
    plant.set_state(0, np.zeros(6), np.full(6, 1e12))
    with pytest.raises(armduet.SimulationError, match="unstable"):
        plant.step([np.zeros(6)], 0.01)
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists() and list(tmp_path.iterdir()) == []


def test_family10_inverse_dynamics_refuses_what_gives_nan() -> None:
    robot = armduet.Puma560()
    try:
        tau = robot.inverse_dynamics(np.zeros(6), np.full(6, 1e200), np.zeros(6))
    except armduet.Error:
        return
    assert np.all(np.isfinite(tau)), tau


# ----------------------------------------------------------------------------- 11. untyped Python errors


def _calls(tmp_path: Path) -> list[tuple[str, object]]:
    robot = armduet.Puma560()
    start = list(armduet.THESIS_START)
    end = list(armduet.THESIS_START + [0.02, 0, 0, 0, 0, 0])
    (tmp_path / "latin1.csv").write_bytes(b"t,q1\n\xff\n")
    return [
        ("pose_from_euler strings", lambda: armduet.pose_from_euler("abc", [1, 2])),
        ("pose_from_euler shape", lambda: armduet.pose_from_euler([0, 0], [0, 0, 0])),
        ("pose_from_euler_deg nan", lambda: armduet.pose_from_euler_deg([0, 0, 0], [float("nan"), 0, 0])),
        ("Limits strings", lambda: armduet.Limits("x", "y", "z")),
        ("Limits torque", lambda: armduet.Limits(np.ones(6), np.ones(6), np.ones(6), torque="yes")),
        ("Limits hand_speed", lambda: armduet.Limits(np.ones(6), np.ones(6), np.ones(6), hand_speed="fast")),
        ("Limits.from_file folder", lambda: armduet.Limits.from_file(tmp_path)),
        ("Limits.from_file bytes", lambda: armduet.Limits.from_file(tmp_path / "latin1.csv")),
        ("Limits.from_mapping list", lambda: armduet.Limits.from_mapping([1, 2])),
        (
            "Limits.from_mapping huge int",
            lambda: armduet.Limits.from_mapping(
                {
                    "units": "rad",
                    "velocity": [10**400] * 6,
                    "acceleration": [1] * 6,
                    "jerk": [1] * 6,
                    "torque": False,
                }
            ),
        ),
        ("plan_line period string", lambda: armduet.plan_line(robot, start, end, period="fast")),
        ("plan_line pose string", lambda: armduet.plan_line(robot, "start", end)),
        ("plan_line flags", lambda: armduet.plan_line(robot, start, end, flags=(1, 2))),
        (
            "plan_line tuning huge",
            lambda: armduet.plan_line(robot, start, end, tuning={"max_bisections": 10**12}),
        ),
        ("plan_line tuning key", lambda: armduet.plan_line(robot, start, end, tuning={"speed": 1})),
        ("plan_path empty", lambda: armduet.plan_path(robot, [])),
        ("plan_path ragged", lambda: armduet.plan_path(robot, [start, [1, 2]])),
        ("check q strings", lambda: armduet.check(robot, "q", period=0.01)),
        ("check empty", lambda: armduet.check(robot, np.zeros((0, 6)), period=0.01)),
        ("check period", lambda: armduet.check(robot, np.zeros((3, 6)), period=None)),
        ("check off_path", lambda: armduet.check(robot, np.zeros((3, 6)), period=0.01, off_path=[True])),
        ("read_csv non-UTF-8", lambda: armduet.read_csv(tmp_path / "latin1.csv")),
        ("read_csv folder", lambda: armduet.read_csv(tmp_path)),
        ("read_csv not a path", lambda: armduet.read_csv(42)),
        ("load_scenario folder", lambda: scenario.load_scenario(tmp_path)),
        ("load_scenario missing", lambda: scenario.load_scenario(tmp_path / "nope.toml")),
        ("scenario_from_mapping 7", lambda: scenario.scenario_from_mapping(7)),
        (
            "scenario_from_mapping list",
            lambda: scenario.scenario_from_mapping({"scenario": {"period": 0.01}, "robot": [[]]}),
        ),
    ]


def test_family11_every_public_error_is_an_armduet_error(tmp_path: Path) -> None:
    for label, call in _calls(tmp_path):
        with pytest.raises(armduet.Error) as err:
            call()
        # The safety net (armduet.inputs.boundary) is not what answers these:
        # each is refused by an explicit check naming the input.
        assert "bad input (" not in str(err.value), (label, str(err.value))
