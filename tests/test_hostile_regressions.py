"""One regression test per hostile-input family, with the family's own
examples. Commands run in-process through :func:`armduet.cli.main` (they
cannot abort the session once their input is checked) except the planner's
families 1 and 2, which run in a subprocess with a time limit, so that a
regression to the aborts and hangs they once caused fails one test instead
of the session.

Every refused case is checked for the same three things: exit status 2,
exactly one line on stderr naming the error class and the input, and
nothing changed on disk (no output, no temporary file, no MUJOCO_LOG.TXT).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from fuzz_harness import cheap_scenario

import armduet
from armduet import cli, scenario

START = ["-0.14", "0.56", "0.39", "0", "90", "90"]
END = ["0", "0.44", "0.48", "30", "60", "60"]
SHORT_END = ["-0.12", "0.56", "0.39", "0", "90", "90"]
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
TABLE = (SCENARIOS / "two_pumas_table.toml").read_text()


def tree(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` with its bytes (to show that nothing changed)."""
    return {
        str(p.relative_to(folder)): p.read_bytes() if p.is_file() else b"<dir>"
        for p in sorted(folder.rglob("*"))
        if not p.is_fifo()
    }


def refused(capsys: pytest.CaptureFixture[str], argv: list[str], *words: str) -> str:
    """Runs a command that must be refused: exit 2, one line on stderr naming ``words``."""
    status = cli.main(argv)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert status == 2, (argv, status, err)
    assert len(lines) == 1, err
    assert lines[0].startswith("armduet") and "Traceback" not in err and "internal error" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def scenario_text(name2: str = "robot2", extra: str = "") -> str:
    return TABLE.replace('name = "robot2"', f"name = {json.dumps(name2)}") + extra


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
    from armduet import resolution

    monkeypatch.chdir(tmp_path)
    cell = scenario.scenario_from_mapping(__import__("tomllib").loads(cheap_scenario("arm-1.a", "arm-2.b")))
    # A workcell built in Python bypasses the loader: the writer checks the names again.
    cell.robots[1].name = "../escaped"
    res = resolution.resolve(cell)
    with pytest.raises(armduet.OutputError, match="robot name"):
        res.write(tmp_path / "o", plots=False)
    assert not (tmp_path / "escaped.csv").exists() and not (tmp_path / "o").exists()


# ----------------------------------------------------------------------------- 4. OS and encoding errors


@pytest.mark.parametrize(
    "argv, words",
    [
        (["check", "missing.csv"], ["InputFileError", "missing.csv", "no such"]),
        (["check", "adir"], ["InputFileError", "adir", "folder"]),
        (
            ["line", "--start", *START, "--end", *END, "--limits", "missing.toml"],
            ["LimitsError", "missing.toml"],
        ),
        (["line", "--start", *START, "--end", *END, "--limits", "adir"], ["LimitsError", "folder"]),
        (["plan", "adir"], ["ScenarioError", "adir", "folder"]),
        (["plan", "plain/x.toml"], ["ScenarioError", "plain/x.toml"]),
        (["plan", "two_pumas_table", "--out", "plain"], ["OutputError", "plain"]),
        (
            ["line", "--start", *START, "--end", *SHORT_END, "--out", "adir"],
            ["OutputError", "adir", "folder"],
        ),
        (["line", "--start", *START, "--end", *SHORT_END, "--out", "plain/x.csv"], ["OutputError", "plain"]),
        (["line", "--start", *START, "--end", *SHORT_END, "--summary", "adir"], ["OutputError", "adir"]),
        (["line", "--start", *START, "--end", *SHORT_END, "--plot", "plain"], ["OutputError", "plain"]),
        (["check", "latin1.csv"], ["InputFileError", "latin1.csv", "line 2", "UTF-8"]),
        (["line", "--start", *START, "--end", *END, "--limits", "latin1.toml"], ["LimitsError", "UTF-8"]),
        (["plan", "latin1.toml"], ["ScenarioError", "latin1.toml", "UTF-8"]),
        (["check", "good.csv"], ["InputFileError", "good.csv.json", "UTF-8"]),
    ],
)
def test_family4_os_and_encoding_errors(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    argv: list[str],
    words: list[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "adir").mkdir()
    (tmp_path / "plain").write_text("a file")
    (tmp_path / "latin1.csv").write_bytes(b"t,q1,q2,q3,q4,q5,q6\n0,1,2,3,4,5,6 caf\xe9\n")
    (tmp_path / "latin1.toml").write_bytes(b"# caf\xe9\n")
    (tmp_path / "good.csv").write_text("t,q1,q2,q3,q4,q5,q6\n0,0,0,0,0,0,0\n")
    (tmp_path / "good.csv.json").write_bytes(b'{"inputs": {"robot": "caf\xe9"}}')
    before = tree(tmp_path)
    refused(capsys, argv, *words)
    assert tree(tmp_path) == before


def test_family4_an_error_after_some_output_changes_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """An output that cannot be written is refused before any work, and a failure in the
    middle of writing (a NaN reaching the writer after the CSV was written) leaves every
    output as it was, with no temporary file (no DIR.tmp) behind."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "o.csv").write_text("previous contents")
    (tmp_path / "plain").write_text("a file")
    before = tree(tmp_path)
    refused(
        capsys,
        ["line", "--start", *START, "--end", *SHORT_END, "--out", "o.csv", "--summary", "plain/s.json"],
        "OutputError",
    )
    assert tree(tmp_path) == before
    # A failure in the middle of writing (a NaN reaching the writer) leaves the old file too.
    traj = armduet.plan_line(
        armduet.Puma560(),
        armduet.THESIS_START,
        armduet.THESIS_START + [0.02, 0, 0, 0, 0, 0],
    )
    from armduet import outputs

    with pytest.raises(armduet.OutputError, match="NaN and infinity"), outputs.transaction() as tx:
        traj.to_csv(tx.file("o.csv"))
        outputs.write_json(tx.file("s.json"), {"value": float("inf")})
    assert tree(tmp_path) == before


# ----------------------------------------------------------------------------- 5. the verifier on damaged files


@pytest.fixture(scope="module")
def trajectory(tmp_path_factory: pytest.TempPathFactory) -> tuple[bytes, bytes]:
    folder = tmp_path_factory.mktemp("t")
    assert cli.main(["line", "--start", *START, "--end", *SHORT_END, "--out", str(folder / "t.csv")]) == 0
    return (folder / "t.csv").read_bytes(), (folder / "t.csv.json").read_bytes()


@pytest.mark.parametrize(
    "damage, words",
    [
        ("truncated", ["InputFileError", "fields", "truncated"]),
        ("short_row", ["InputFileError", "line 5", "fields"]),
        ("sidecar {bad", ["InputFileError", "t.csv.json", "not valid JSON"]),
        ("sidecar {}", ["InputFileError", "t.csv.json", "missing key 'inputs'"]),
        ('period_s = "fast"', ["InputFileError", "period_s", "'fast'"]),
        ("header only", ["InputFileError", "no set points"]),
        ("text cell", ["InputFileError", "line 3, column q2", "not a number"]),
    ],
)
def test_family5_check_reports_what_is_wrong_with_a_file(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    trajectory: tuple[bytes, bytes],
    damage: str,
    words: list[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    data, side = trajectory
    lines = data.split(b"\r\n")
    if damage == "truncated":
        data = data[: len(data) // 2]
    elif damage == "short_row":
        lines[4] = b",".join(lines[4].split(b",")[:10])
        data = b"\r\n".join(lines)
    elif damage == "sidecar {bad":
        side = b"{bad"
    elif damage == "sidecar {}":
        side = b"{}"
    elif damage == 'period_s = "fast"':
        doc = json.loads(side)
        doc["inputs"]["period_s"] = "fast"
        side = json.dumps(doc).encode()
    elif damage == "header only":
        data = lines[0] + b"\r\n"
    elif damage == "text cell":
        cells = lines[2].split(b",")
        cells[23] = b"abc"
        lines[2] = b",".join(cells)
        data = b"\r\n".join(lines)
    (tmp_path / "t.csv").write_bytes(data)
    (tmp_path / "t.csv.json").write_bytes(side)
    refused(capsys, ["check", "t.csv"], *words)


# ----------------------------------------------------------------------------- 6. scenario entries of the wrong kind


@pytest.mark.parametrize(
    "text, where",
    [
        ("scenario = 7\n", "[scenario]: must be a table, got 7"),
        ("robot = [1, 2]\n[scenario]\nperiod = 0.01\n", "robot[0]: must be a table, got 1"),
    ],
)
def test_family6_entries_of_the_wrong_kind(tmp_path: Path, text: str, where: str) -> None:
    path = tmp_path / "s.toml"
    path.write_text(text)
    with pytest.raises(armduet.ScenarioError) as err:
        scenario.load_scenario(path)
    assert where in str(err.value) and str(path) in str(err.value)


def test_family6_move_list_of_numbers() -> None:
    import tomllib

    doc = tomllib.loads(TABLE)
    doc["robot"][0]["move"] = [1]
    with pytest.raises(armduet.ScenarioError, match=r"robot 'robot1'.move\[0\]: must be a table, got 1"):
        scenario.scenario_from_mapping(doc)


# ----------------------------------------------------------------------------- 7. the argument parser


def test_family7_wrong_count_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as ex:
        cli.main(["ik", "0", "0", "0", "0", "0"])
    err = capsys.readouterr().err
    assert ex.value.code == 2 and len(err.strip().splitlines()) == 1
    assert "X Y Z ALPHA BETA GAMMA" in err and "TypeError" not in err


@pytest.mark.parametrize("angle", ["-1e-3", "-1.4e-1", "-.5", "-1E+1"])
def test_family7_negative_scientific_numbers_are_numbers(
    capsys: pytest.CaptureFixture[str], angle: str
) -> None:
    assert cli.main(["ik", "-0.14", "0.56", "0.39", angle, "90", "90"]) == 0
    assert "ARM=" in capsys.readouterr().out
    args = cli.build_parser().parse_args(
        ["line", "--start", "-1.4e-1", "0.56", "0.39", angle, "90", "90", "--end", *END]
    )
    assert args.start == [-0.14, 0.56, 0.39, float(angle), 90.0, 90.0]
    assert cli.main(["fk", angle, "-1e-3", "0", "0", "0", "0"]) == 0


# ----------------------------------------------------------------------------- 8. unknown names and huge values


def test_family8_unknown_robot_names(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    refused(capsys, ["report", "two_pumas_table", "--moving", "nobody"], "--moving 'nobody'", "robot1")
    refused(capsys, ["map", "two_pumas_table", "--other", "nobody"], "--other 'nobody'")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize(
    "edit, words",
    [
        (("start_time = 0.0", "start_time = 1e6"), ["start_time", "3600"]),
        (("[scenario]", "[resolve]\nclearance = 1e300\n\n[scenario]"), ["clearance", "1e+300"]),
        (("sphere_radius = 0.10", "sphere_radius = 1e300"), ["sphere_radius", "1e+300"]),
        (("position = [0.0, 0.0, 0.0]", "position = [1e300, 0.0, 0.0]"), ["base.position", "1e+300"]),
    ],
)
def test_family8_huge_values_name_the_key(tmp_path: Path, edit: tuple[str, str], words: list[str]) -> None:
    path = tmp_path / "s.toml"
    path.write_text(TABLE.replace(*edit, 1))
    with pytest.raises(armduet.ScenarioError) as err:
        scenario.load_scenario(path)
    for w in words:
        assert w in str(err.value)
    assert "radius_sum" not in str(err.value)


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
