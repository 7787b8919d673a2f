"""Regression tests of the hostile-input families 6-8 (scenario entries of the wrong kind, the argument parser, unknown names and huge values), one per family, with the
family's own examples. How commands are run and what every refused case is
checked for: :mod:`hostile_blocks`.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hostile_blocks import END, TABLE, refused

import armduet
from armduet import cli, scenario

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
