"""The planner through the Python API and the CLI, checked by the verifier."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import armduet

START, END, VIA_END = armduet.THESIS_START, armduet.THESIS_END, armduet.SECTION_6_3_END


@pytest.fixture(scope="module")
def robot() -> armduet.Arm:
    return armduet.Puma560()


@pytest.fixture(scope="module")
def optimal(robot: armduet.Arm) -> armduet.Trajectory:
    return armduet.plan_line(robot, START, END, period=0.01)


def distance_from_line(p: np.ndarray) -> np.ndarray:
    d = END[:3] - START[:3]
    lam = np.clip((p - START[:3]) @ d / (d @ d), 0, 1)
    return np.linalg.norm(p - (START[:3] + lam[:, None] * d), axis=1)


def test_optimal_thesis_line(robot: armduet.Arm, optimal: armduet.Trajectory) -> None:
    s = optimal.summary()
    assert s["verification"]["passed"], s["verification"]["violations"][:5]
    assert optimal.duration <= 1.62 + 1e-9
    # Every set point on the line: FK of q, recomputed here with numpy, within 1e-9 m.
    p = robot.fk(optimal.q)[:, :3, 3]
    assert np.max(distance_from_line(p)) < 1e-9
    # Bounds of Table 6.2 from the q columns alone (1e-9 relative + differencing noise).
    lim = armduet.Limits.table_6_2()
    t = 0.01
    q = np.vstack([np.repeat(optimal.q[:1], 3, 0), optimal.q, np.repeat(optimal.q[-1:], 2, 0)])
    v = np.diff(q, axis=0) / t
    a = np.diff(v, axis=0) / t
    j = np.diff(a, axis=0) / t
    for arr, bound, n in ((v, lim.velocity, 1), (a, lim.acceleration, 2), (j, lim.jerk, 3)):
        assert np.all(np.abs(arr) <= bound * (1 + 1e-9) + 2**n * 1e-13 / t**n)
    np.testing.assert_allclose(
        np.degrees(optimal.q[0]), [-57.83, -99.07, 6.91, 86.57, 32.23, 94.05], atol=0.005
    )


def test_arrays_and_summary(optimal: armduet.Trajectory) -> None:
    n = len(optimal)
    assert optimal.q.shape == (n, 6) and optimal.p.shape == (n, 3) and optimal.tau.shape == (n, 6)
    assert optimal.k[0] == 0 and optimal.t[-1] == pytest.approx((n - 1) * 0.01)
    assert set(optimal.phase) <= {"acceleration", "deceleration", "relaxation", "dwell"}
    s = optimal.summary()
    for key in (
        "duration_s",
        "break_points",
        "relaxation_points",
        "verification",
        "compute_time_s",
        "inputs",
    ):
        assert key in s
    usage = s["verification"]["usage"]
    assert len(usage) == 6 and all("jerk" in u for u in usage)
    # A minimum-time plan runs some joint within 1 % of a bound (the SLP stops
    # at the first feasible point of the shortest K, not on the boundary).
    assert max(u[b]["peak_ratio"] for u in usage for b in ("velocity", "acceleration", "jerk")) > 0.99


def test_thesis_method_and_periods(robot: armduet.Arm) -> None:
    for period in (0.01, 0.02, 0.03):
        tr = armduet.plan_line(robot, START, END, period=period, method="thesis")
        s = tr.summary()
        assert s["verification"]["passed"], (period, s["verification"]["violations"][:3])
        assert s["thesis"][0]["forward_points"] > 0
    # The thesis's own branch reproduces Table 6.1's counts (see README).
    tr = armduet.plan_line(robot, START, END, period=0.01, method="thesis", flags=(-1, -1, 1))
    th = tr.summary()["thesis"][0]
    assert 118 <= th["forward_points"] <= 124 and 118 <= th["backward_points"] <= 124
    assert 81 <= th["break_points"][0] <= 86


def test_torque_bounds_and_payload(robot: armduet.Arm) -> None:
    limits = armduet.Limits.table_6_2(torque=True)
    for payload in (None, armduet.Payload(2.5, com=[0, 0, 0.05])):
        tr = armduet.plan_line(robot, START, END, period=0.01, limits=limits, payload=payload)
        s = tr.summary()
        assert s["verification"]["passed"]
        assert all("torque" in u for u in s["verification"]["usage"])
        lo, hi = robot.torque_limits(tr.q, tr.qd)
        assert np.all(tr.tau <= hi + 1e-6) and np.all(tr.tau >= lo - 1e-6)


def test_short_period_and_slerp(robot: armduet.Arm) -> None:
    tr = armduet.plan_line(robot, START, END, period=0.004, orientation="slerp")
    assert tr.summary()["verification"]["passed"]


def test_hand_speed_limit(robot: armduet.Arm) -> None:
    limits = armduet.Limits(*armduet.Limits.table_6_2().__dict__.values())
    import dataclasses

    limits = dataclasses.replace(limits, hand_speed=0.1)
    tr = armduet.plan_line(robot, START, END, period=0.01, limits=limits)
    assert tr.summary()["verification"]["passed"]
    speed = np.linalg.norm(np.diff(tr.p, axis=0), axis=1) / 0.01
    assert speed.max() <= 0.1 * (1 + 1e-9) + 1e-7


def test_connected_segments(robot: armduet.Arm) -> None:
    for method in ("optimal", "thesis"):
        tr = armduet.plan_path(robot, [START, END, VIA_END], period=0.01, method=method)
        s = tr.summary()
        assert s["verification"]["passed"], method
        pos, rot = s["segment_end_errors_m_deg"][0]
        assert pos < 1e-9 and rot < 1e-7
        # The arm stops at the corner: two dwell set points there.
        corner = np.flatnonzero(np.array(tr.phase) == "dwell")
        assert len(corner) >= 3


def test_check_catches_a_tampered_trajectory(robot: armduet.Arm, optimal: armduet.Trajectory) -> None:
    q = optimal.q.copy()
    assert armduet.check(robot, q, period=0.01, waypoints=[START, END])["passed"]
    q[50, 3] += 1e-4  # 0.1 mrad on joint 4 at k = 50: a jerk spike of 1e-4 / T^3 = 100 rad/s^3
    report = armduet.check(robot, q, period=0.01, waypoints=[START, END])
    assert not report["passed"]
    hit = [v for v in report["violations"] if v["k"] in (50, 51, 52, 53) and v["joint"] == 4]
    assert any(v["bound"] == "jerk" for v in hit)
    assert any(v["bound"] == "line" and v["k"] == 50 for v in report["violations"])


def test_planning_errors(robot: armduet.Arm) -> None:
    with pytest.raises(armduet.UnreachableError):
        armduet.plan_line(robot, START, [1.5, 0, 0.4, 0, 0, 0])
    with pytest.raises(armduet.PathError, match="path cannot be followed at lambda"):
        # Both ends reachable, but the line passes through the shoulder-offset cylinder.
        armduet.plan_line(robot, START, [0.14, -0.56, 0.39, *np.radians([0, 90, 90])])
    with pytest.raises(armduet.ParameterError, match="period"):
        armduet.plan_line(robot, START, END, period=-0.01)
    with pytest.raises(armduet.InvalidInputError, match="method"):
        armduet.plan_line(robot, START, END, method="fastest")
    with pytest.raises(armduet.LimitsError, match=r"limits.jerk\[2\]"):
        armduet.Limits(np.ones(6), np.ones(6), np.array([1, -1, 1, 1, 1, 1.0]))


def test_limits_files(tmp_path: Path) -> None:
    good = tmp_path / "limits.toml"
    good.write_text(
        'units = "deg"\nvelocity = [100, 95, 100, 150, 130, 110]\nacceleration = [45, 40, 75, 70, 90, 80]\n'
        "jerk = [700, 500, 2100, 4000, 2100, 8100]\ntorque = false\n"
    )
    lim = armduet.Limits.from_file(good)
    np.testing.assert_allclose(lim.jerk, armduet.Limits.table_6_2().jerk)
    cases = {
        "missing key 'jerk'": 'units = "deg"\nvelocity = [1,1,1,1,1,1]\nacceleration = [1,1,1,1,1,1]\ntorque = false\n',
        r"velocity\[4\] must be positive": 'units = "rad"\nvelocity = [1,1,1,0,1,1]\nacceleration = [1,1,1,1,1,1]\njerk = [1,1,1,1,1,1]\ntorque = false\n',
        "units must be": 'units = "rpm"\nvelocity = [1,1,1,1,1,1]\nacceleration = [1,1,1,1,1,1]\njerk = [1,1,1,1,1,1]\ntorque = false\n',
        "list of 6 numbers": 'units = "rad"\nvelocity = [1,1,1]\nacceleration = [1,1,1,1,1,1]\njerk = [1,1,1,1,1,1]\ntorque = false\n',
        "missing key 'torque'": 'units = "rad"\nvelocity = [1,1,1,1,1,1]\nacceleration = [1,1,1,1,1,1]\njerk = [1,1,1,1,1,1]\n',
        "unknown key": 'units = "rad"\nvelocity = [1,1,1,1,1,1]\nacceleration = [1,1,1,1,1,1]\njerk = [1,1,1,1,1,1]\ntorque = false\nspeed = 3\n',
    }
    for message, text in cases.items():
        bad = tmp_path / "bad.toml"
        bad.write_text(text)
        with pytest.raises(armduet.LimitsError, match=message):
            armduet.Limits.from_file(bad)


def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "armduet.cli", *args], capture_output=True, text=True, cwd=cwd, timeout=300
    )


def test_cli_line_check_and_plots(tmp_path: Path) -> None:
    out = cli(
        "line",
        "--start",
        "-0.14",
        "0.56",
        "0.39",
        "0",
        "90",
        "90",
        "--end",
        "0",
        "0.44",
        "0.48",
        "30",
        "60",
        "60",
        "--method",
        "thesis",
        "--out",
        "t.csv",
        "--summary",
        "s.json",
        "--plot",
        "figs",
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "verified: yes" in out.stdout
    summary = json.loads((tmp_path / "s.json").read_text())
    assert summary["method"] == "thesis" and summary["inputs"]["period_s"] == 0.01
    header = (tmp_path / "t.csv").read_text().splitlines()[0].split(",")
    assert (
        header[:4] == ["k", "t", "lambda", "length"]
        and "tau6" in header
        and header[-2:] == ["phase", "segment"]
    )
    units = json.loads((tmp_path / "t.csv.json").read_text())["columns"]
    assert units["q1"] == "rad" and units["tau1"] == "N m"
    for name in ("joint1.png", "joint6.svg", "traveled_length.png"):
        assert (tmp_path / "figs" / name).stat().st_size > 1000
    ok = cli("check", "t.csv", cwd=tmp_path)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    # Tamper with one joint value: check exits 1 and names set point, joint and bound.
    lines = (tmp_path / "t.csv").read_text().splitlines()
    cols = lines[0].split(",")
    row = lines[40].split(",")
    row[cols.index("q2")] = repr(float(row[cols.index("q2")]) + 1e-3)
    lines[40] = ",".join(row)
    (tmp_path / "bad.csv").write_text("\n".join(lines) + "\n")
    (tmp_path / "bad.csv.json").write_text((tmp_path / "t.csv.json").read_text())
    bad = cli("check", "bad.csv", cwd=tmp_path)
    assert bad.returncode == 1
    assert "k=39 joint 2" in bad.stdout and "jerk bound" in bad.stdout


def test_cli_errors_name_the_problem(tmp_path: Path) -> None:
    out = cli(
        "line",
        "--start",
        "-0.14",
        "0.56",
        "0.39",
        "0",
        "90",
        "90",
        "--end",
        "1.5",
        "0",
        "0.4",
        "0",
        "0",
        "0",
        cwd=tmp_path,
    )
    assert out.returncode == 2 and "UnreachableError" in out.stderr
    out = cli(
        "line",
        "--start",
        "-0.14",
        "0.56",
        "0.39",
        "0",
        "90",
        "90",
        "--end",
        "0",
        "0.44",
        "0.48",
        "30",
        "60",
        "60",
        "--limits",
        "missing.toml",
        cwd=tmp_path,
    )
    assert out.returncode == 2 and "no such limits file" in out.stderr


def test_infeasible_thesis_plan_names_joint_and_bound() -> None:
    # A drive whose voltage runs out at a fifth of the PUMA's no-load speeds:
    # the greedy thesis search runs joint 5 into its back-EMF limit.
    weak = armduet.Puma560()
    env = weak.torque_envelope
    weak.set_torque_envelope(env["peak"], env["stall"], env["no_load_speed"] * 0.2)
    limits = armduet.Limits.table_6_2(torque=True)
    with pytest.raises(
        armduet.InfeasibleError, match=r"lambda = 0\.\d+ \(k = \d+\): a step of .* violates joint \d torque"
    ):
        armduet.plan_line(weak, START, END, method="thesis", limits=limits)
    # The minimum-time planner slows down instead, and stays within the envelope.
    tr = armduet.plan_line(weak, START, END, limits=limits)
    assert tr.summary()["verification"]["passed"]


@pytest.mark.parametrize(
    "key, value, bound", [("velocity", 1e-6, "VB"), ("velocity", 1e-300, "VB"), ("acceleration", 1e-12, "AB")]
)
def test_tiny_limits_from_a_file_are_a_typed_error_naming_the_bound(
    robot: armduet.Arm, tmp_path: Path, key: str, value: float, bound: str
) -> None:
    # Hostile input, family 1 (tiny bounds): these once asked for 11-40 GB and aborted the process.
    rows = {"velocity": [1.0] * 6, "acceleration": [1.0] * 6, "jerk": [10.0] * 6}
    rows[key] = [value] * 6
    text = 'units = "rad"\ntorque = false\n' + "".join(f"{k} = {v}\n" for k, v in rows.items())
    (tmp_path / "tiny.toml").write_text(text)
    limits = armduet.Limits.from_file(tmp_path / "tiny.toml")
    with pytest.raises(armduet.InfeasibleError, match=rf"{bound} = .*max_periods"):
        armduet.plan_line(robot, START, END, period=0.01, limits=limits)
