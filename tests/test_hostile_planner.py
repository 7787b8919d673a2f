"""Regression tests of the hostile-input families 1-3 (small limits, valid input that never finishes, robot names become paths), one per family, with the
family's own examples. How commands are run and what every refused case is
checked for: :mod:`hostile_blocks`.
"""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import pytest
from fuzz_harness import cheap_scenario
from hostile_blocks import END, START, TABLE, refused, scenario_text, tree

import armduet
from armduet import scenario

# ----------------------------------------------------------------------------- 1. small positive limits


def _capped() -> None:
    # 2 GiB of address space: an allocation sized from a tiny bound fails at once
    # (the issue saw 3.4 GB held for 16 s) instead of crowding a shared machine.
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (2**31, 2**31))


def _armduet(tmp_path: Path, *args: str, timeout: float) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "armduet.cli", *args],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=timeout,
        preexec_fn=_capped,
    )


def _line_subprocess(tmp_path: Path, *args: str, timeout: float) -> subprocess.CompletedProcess[str]:
    return _armduet(tmp_path, "line", "--start", *START, "--end", *END, *args, timeout=timeout)


LIMITS = 'units = "rad"\ntorque = false\nvelocity = {v}\nacceleration = {a}\njerk = {j}\n'


@pytest.mark.parametrize(
    "kind, value", [("velocity", 1e-6), ("velocity", 1e-300), ("acceleration", 1e-12), ("velocity", 1e-3)]
)
def test_family1_small_limits_give_a_typed_error_not_an_abort(
    tmp_path: Path, kind: str, value: float
) -> None:
    lim = {"v": [1.0] * 6, "a": [1.0] * 6, "j": [10.0] * 6}
    lim[kind[0]] = [value] * 6
    (tmp_path / "l.toml").write_text(LIMITS.format(**lim))
    try:
        out = _line_subprocess(tmp_path, "--limits", "l.toml", "--out", "o.csv", timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{kind} = [{value}]*6: no answer in 30 s")
    assert out.returncode in (0, 1, 2), (out.returncode, out.stderr[-500:])
    if out.returncode == 2:
        assert len(out.stderr.strip().splitlines()) == 1 and "armduet line:" in out.stderr, out.stderr


def test_family1_inline_limits_of_a_scenario(tmp_path: Path) -> None:
    inline = 'limits = { units = "rad", velocity = [1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6], acceleration = [1, 1, 1, 1, 1, 1], jerk = [10, 10, 10, 10, 10, 10], torque = false }'
    (tmp_path / "s.toml").write_text(TABLE.replace('limits = "table_6_2"', inline, 1))
    try:
        out = _armduet(tmp_path, "plan", "s.toml", "--out", "o", "--no-plots", timeout=60)
    except subprocess.TimeoutExpired:
        pytest.fail("no answer in 60 s")
    assert out.returncode in (0, 1, 2, 3), (out.returncode, out.stderr[-500:])
    assert "Traceback" not in out.stderr


# ----------------------------------------------------------------------------- 2. valid input that never finishes


@pytest.mark.parametrize(
    "args",
    [
        ("--limits", "readme.toml"),  # the README's example limits: hand_speed 0.5, hand_angular_speed 60
        ("--period", "0.0001"),
    ],
)
def test_family2_valid_input_finishes(tmp_path: Path, args: tuple[str, ...]) -> None:
    (tmp_path / "readme.toml").write_text(
        'units = "deg"\nvelocity = [100, 95, 100, 150, 130, 110]\nacceleration = [45, 40, 75, 70, 90, 80]\n'
        "jerk = [700, 500, 2100, 4000, 2100, 8100]\ntorque = false\nhand_speed = 0.5\nhand_angular_speed = 60\n"
    )
    try:
        # 30 s is 200 times the 0.15 s this line takes without the hand limits (the
        # issue saw 14 s, 36 s and no answer in 40 s): a generous bound for a loaded machine.
        out = _line_subprocess(tmp_path, *args, timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{args}: no answer in 30 s")
    assert out.returncode in (0, 1, 2), out.stderr[-500:]


# ----------------------------------------------------------------------------- 3. robot names become paths


@pytest.mark.parametrize(
    "name",
    ["../escaped", "/abs/dir/x", "left/arm", "a" * 300, "a\u0000b", "..", "robot 2", "con", "robot2_move1"],
)
def test_family3_unsafe_robot_names_are_refused_at_load(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, name: str
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(scenario_text(name))
    (tmp_path / "o").mkdir()
    (tmp_path / "o" / "keep.txt").write_text("previous")
    before = tree(tmp_path)
    refused(capsys, ["plan", "s.toml", "--out", "o", "--no-plots"], "ScenarioError", "robot[1].name")
    assert tree(tmp_path) == before
    assert not Path("/abs/dir/x.csv").exists()


def test_family3_names_that_would_write_the_same_files(tmp_path: Path) -> None:
    two_moves = TABLE.replace('name = "robot1"', 'name = "arm"')
    with pytest.raises(armduet.ScenarioError, match="robot2_move1|_move"):
        scenario.scenario_from_mapping(
            __import__("tomllib").loads(two_moves.replace('name = "robot2"', 'name = "arm_move1"'))
        )
    with pytest.raises(armduet.ScenarioError, match="letter case"):
        scenario.scenario_from_mapping(
            __import__("tomllib").loads(TABLE.replace('name = "robot2"', 'name = "ROBOT1"'))
        )


def test_family3_a_safe_name_writes_inside_out_only(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from armduet import resolve

    monkeypatch.chdir(tmp_path)
    cell = scenario.scenario_from_mapping(__import__("tomllib").loads(cheap_scenario("arm-1.a", "arm-2.b")))
    # A workcell built in Python bypasses the loader: the writer checks the names again.
    # (A robot's name is its placement's, and a placement is frozen: the robot gets a new one.)
    robot = cell.robots[1]
    robot.placement = dataclasses.replace(robot.placement, name="../escaped")
    res = resolve.resolve(cell)
    with pytest.raises(armduet.OutputError, match="robot name"):
        res.write(tmp_path / "o", plots=False)
    assert not (tmp_path / "escaped.csv").exists() and not (tmp_path / "o").exists()
