"""Any six-axis arm: the built-in arms and published URDFs against
pinocchio built from the same URDF by pinocchio's own reader, the IK round
trip through Python, the typed errors for bad descriptions, and the CLI.

``ARMDUET_ARM_STATES`` sets the seeded states per arm (default 1,000, the
issue's count).
"""

from __future__ import annotations

import importlib.metadata
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import armduet

STATES = int(os.environ.get("ARMDUET_ARM_STATES", "1000"))


def _erd(sub: str) -> Path:
    """A file of the example-robot-data package (installed by the test extra)."""
    dist = importlib.metadata.distribution("example-robot-data")
    return Path(str(dist.locate_file(f"cmeel.prefix/share/example-robot-data/robots/{sub}")))


#: Six-axis URDFs of example-robot-data: (file, tip link).
PUBLISHED: list[tuple[str, str]] = [
    ("ur_description/urdf/ur3_robot.urdf", "tool0"),
    ("ur_description/urdf/ur5_robot.urdf", "tool0"),
    ("ur_description/urdf/ur10_robot.urdf", "tool0"),
    ("z1_description/urdf/z1.urdf", "link06"),
]


def _states(robot: armduet.Arm, n: int, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lim = np.clip(robot.joint_limits, -np.pi, np.pi)
    rng = np.random.default_rng(seed)
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, 6))
    return q, rng.uniform(-2, 2, size=(n, 6)), rng.uniform(-5, 5, size=(n, 6))


def _pin_model(urdf: Path, joints: list[str] | None = None) -> pin.Model:
    """pinocchio's model of a URDF; joints other than ``joints`` (a gripper's)
    locked at 0, as armduet's reader holds joints off the chain."""
    model = pin.buildModelFromUrdf(str(urdf))
    if joints is not None:
        lock = [model.getJointId(n) for n in model.names[1:] if n not in joints]
        if lock:
            model = pin.buildReducedModel(model, lock, pin.neutral(model))
    # Every remaining joint is a one-dof revolute (nq = nv = 6).
    assert model.nq == 6 and model.nv == 6, (urdf, model.nq)
    return model


def _compare(robot: armduet.Arm, model: pin.Model, tip: str, seed: int, label: str) -> dict[str, float]:
    data = model.createData()
    frame = model.getFrameId(tip)
    q, qd, qdd = _states(robot, STATES, seed)
    ours_fk = robot.fk(q)
    ours_j = robot.jacobian(q)
    ours_tau = robot.inverse_dynamics(q, qd, qdd)
    ours_m = robot.mass_matrix(q)
    ours_g = robot.gravity(q)
    worst = dict.fromkeys(("fk_m", "fk_rot", "jacobian", "rne_Nm", "mass", "gravity_Nm"), 0.0)
    for k in range(STATES):
        pin.framesForwardKinematics(model, data, q[k])
        placement = data.oMf[frame]
        worst["fk_m"] = max(worst["fk_m"], float(np.abs(placement.translation - ours_fk[k, :3, 3]).max()))
        worst["fk_rot"] = max(worst["fk_rot"], float(np.abs(placement.rotation - ours_fk[k, :3, :3]).max()))
        jac = pin.computeFrameJacobian(model, data, q[k], frame, pin.LOCAL_WORLD_ALIGNED)
        worst["jacobian"] = max(worst["jacobian"], float(np.abs(jac - ours_j[k]).max()))
        tau = pin.rnea(model, data, q[k], qd[k], qdd[k])
        worst["rne_Nm"] = max(worst["rne_Nm"], float(np.abs(tau - ours_tau[k]).max()))
        m = pin.crba(model, data, q[k])
        m = np.triu(m) + np.triu(m, 1).T
        worst["mass"] = max(worst["mass"], float(np.abs(m - ours_m[k]).max()))
        g = pin.computeGeneralizedGravity(model, data, q[k])
        worst["gravity_Nm"] = max(worst["gravity_Nm"], float(np.abs(g - ours_g[k]).max()))
    # The bounds: FK to 1e-12 m; torques (and the mass matrix, whose
    # columns are torques per unit acceleration) to 1e-9 N m. Both libraries
    # sum the same terms in other orders; only rounding differs (~1e-14 here).
    assert worst["fk_m"] < 1e-12 and worst["fk_rot"] < 1e-12, (label, worst)
    assert worst["jacobian"] < 1e-12, (label, worst)
    assert worst["rne_Nm"] < 1e-9 and worst["mass"] < 1e-9 and worst["gravity_Nm"] < 1e-9, (label, worst)
    return worst


@pytest.mark.parametrize("name", armduet.arm_names())
def test_builtin_arm_against_pinocchio(name: str, tmp_path: Path) -> None:
    robot = armduet.arm(name)
    urdf = tmp_path / f"{name}.urdf"
    urdf.write_text(robot.to_urdf())
    model = _pin_model(urdf)
    # Rotor inertia is not part of URDF; pinocchio adds it as armature, as the core does.
    model.armature[:] = robot.reflected_inertias
    _compare(robot, model, "tool0", 1, name)


@pytest.mark.parametrize(("sub", "tip"), PUBLISHED)
def test_published_urdf_against_pinocchio(sub: str, tip: str) -> None:
    path = _erd(sub)
    robot = armduet.Arm.from_urdf(path, tip_link=tip)
    model = _pin_model(path, robot.describe()["joint_names"])
    _compare(robot, model, tip, 2, sub)


@pytest.mark.parametrize(("sub", "tip"), PUBLISHED)
def test_published_urdf_ik_round_trip(sub: str, tip: str) -> None:
    robot = armduet.Arm.from_urdf(_erd(sub), tip_link=tip)
    q, _, _ = _states(robot, 300, 3)
    poses = robot.fk(q)
    branches, _flags, found = robot.ik_branches(poses)
    reached = robot.fk(branches.reshape(-1, 6), check_range=False).reshape(len(q), 8, 4, 4)
    err = np.abs(reached - poses[:, None])[found].max()
    # 1e-10 m and rad: the bound for every returned solution.
    assert err < 1e-10, (sub, robot.family, err)
    assert found.any(axis=1).all()


def test_numeric_ik_agrees_with_the_closed_form() -> None:
    robot = armduet.arm("kuka_kr6_r900")
    numeric = robot.with_numeric_ik()
    assert numeric.family == "numeric"
    q, _, _ = _states(robot, 100, 4)
    for k in range(len(q)):
        pose = robot.fk(q[k])
        a = robot.ik(pose, nearest=q[k], ignore_ranges=True)[0]
        b = numeric.ik(pose, nearest=q[k], ignore_ranges=True)[0]
        assert (a.arm, a.elbow, a.wrist) == (b.arm, b.elbow, b.wrist)
        # Both reach the pose to 1e-10 (their residual bound); q agrees to 1e-7 away from singularities.
        if abs(np.linalg.det(robot.jacobian(q[k]))) > 1e-3:
            assert np.abs(a.q - b.q).max() < 1e-7


def test_registry_data_and_describe() -> None:
    for name in armduet.arm_names():
        robot = armduet.arm(name)
        d = robot.describe()
        assert d["sources"], name
        if name != "puma560":
            assert len(d["joint_names"]) == 6 and robot.smoothness_limits is not None
            assert any("estimate" in n for n in d["notes"]), name
            assert {c["link"] for c in d["capsules"]} >= set(range(1, 7)), name
    assert armduet.arm("kuka_kr6_r900").describe()["inertia_estimated"]
    assert not armduet.arm("ur5e").describe()["inertia_estimated"]
    # The PUMA's link frames are its DH frames, and Puma560() is the registry's puma560.
    q = np.array([0.3, -0.2, 0.5, 0.1, -0.4, 0.7])
    assert np.array_equal(armduet.Puma560().fk(q), armduet.arm("puma560").fk(q))


URDF_GOOD = """<robot name="six">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <link name="l4"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
  <link name="l5"/>
  <link name="l6"><inertial><mass value="0.2"/><inertia ixx="0.001" iyy="0.001" izz="0.001"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0.1 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/><axis xyz="1 0 0"/><limit lower="-3" upper="3"/></joint>
</robot>"""


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("<robot><link name='a'></robot>", ["malformed"]),
        (
            URDF_GOOD.replace('<joint name="j3" type="revolute">', '<joint name="j3" type="prismatic">'),
            ['"j3"', "prismatic"],
        ),
        (
            URDF_GOOD.replace('<joint name="j6" type="revolute">', '<joint name="j6" type="fixed">'),
            ["5 revolute", "six"],
        ),
        (
            URDF_GOOD.replace(
                "</robot>",
                '<link name="l7"/><joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/>'
                '<axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint></robot>',
            ),
            ["7 revolute", "j7"],
        ),
        (
            URDF_GOOD.replace(
                '<limit lower="-2" upper="2"/></joint>\n  <joint name="j3"', '</joint>\n  <joint name="j3"'
            ),
            ['"j2"', "limit"],
        ),
    ],
)
def test_bad_urdf_is_a_model_error_naming_the_element(text: str, words: list[str]) -> None:
    with pytest.raises(armduet.ModelError) as err:
        armduet.Arm.from_urdf_string(text, source="cell.urdf")
    msg = str(err.value)
    assert "cell.urdf" in msg
    for w in words:
        assert w in msg, (w, msg)
    assert isinstance(err.value, armduet.ParameterError)


def test_missing_inertial_serves_kinematics_and_refuses_dynamics() -> None:
    robot = armduet.Arm.from_urdf_string(URDF_GOOD, source="cell.urdf")
    q = np.array([0.1, 0.2, -0.3, 0.4, 0.5, 0.6])
    pose = robot.fk(q)
    assert np.abs(robot.fk(robot.ik(pose, nearest=q)[0].q) - pose).max() < 1e-10
    for call in (
        lambda: robot.inverse_dynamics(q, q, q),
        lambda: robot.mass_matrix(q),
        lambda: robot.gravity(q),
        lambda: armduet._core.Controller("adaptive", 0.01, robot),
    ):
        with pytest.raises(armduet.ModelError, match="l5.*inertial"):
            call()


def test_unknown_model_lists_the_known_ones() -> None:
    with pytest.raises(armduet.ModelError) as err:
        armduet.arm("ur7")
    for name in armduet.arm_names():
        assert name in str(err.value)


def test_scenario_model_keys(tmp_path: Path) -> None:
    from armduet import scenario

    base = {
        "scenario": {"period": 0.01},
        "robot": [
            {
                "name": "r",
                "model": "ur5e",
                "base": {"position": [0, 0, 0], "euler_deg": [0, 0, 0]},
                "sphere_radius": 0.08,
                "limits": "model",
                "move": [{"start": [0.4, -0.2, 0.3, 180, 0, 0], "end": [0.4, 0.2, 0.3, 180, 0, 0]}],
            }
        ],
    }
    cell = scenario.scenario_from_mapping(base, str(tmp_path / "cell.toml"))
    assert cell.robots[0].placement.arm.key == "ur5e"
    assert cell.describe()["robots"][0]["model"] == "ur5e"
    (tmp_path / "arm.urdf").write_text(armduet.arm("ur5e").to_urdf())
    base["robot"][0]["model"] = {"urdf": "arm.urdf"}
    base["robot"][0]["limits"] = "table_6_2"
    # The exported URDF has no collision geometry, so the whole-arm model
    # (the default for a cell that is not the thesis's) has no capsules for it.
    with pytest.raises(scenario.ScenarioError, match="carries no collision capsules"):
        scenario.scenario_from_mapping(base, str(tmp_path / "cell.toml"))
    base["scenario"]["collision"] = "wrist_sphere"
    cell = scenario.scenario_from_mapping(base, str(tmp_path / "cell.toml"))
    assert cell.robots[0].placement.arm.family == "ur"
    base["robot"][0]["model"] = "ur7"
    with pytest.raises(scenario.ScenarioError, match="ur7.*known models"):
        scenario.scenario_from_mapping(base, str(tmp_path / "cell.toml"))


def test_cli_model_option(tmp_path: Path) -> None:
    def run(*a: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run(
            [sys.executable, "-m", "armduet.cli", *a], capture_output=True, text=True, check=False
        )

    out = run("fk", "--model", "ur5e", "10", "-80", "90", "-90", "-90", "0")
    assert out.returncode == 0, out.stderr
    q = np.radians([10, -80, 90, -90, -90, 0])
    p = armduet.arm("ur5e").fk(q)[:3, 3]
    assert f"{p[0]:.6f}" in out.stdout
    out = run("ik", "--model", "kuka_kr6_r900", "0.5", "0.1", "0.5", "0", "90", "0")
    assert out.returncode == 0 and "SHOULDER=" in out.stdout, out.stderr
    out = run("arm", "abb_irb2400", "--info")
    assert out.returncode == 0 and "estimate" in out.stdout and "ros-industrial/abb@" in out.stdout
    out = run("arm")
    assert all(n in out.stdout for n in armduet.arm_names())
    out = run("fk", "--model", "ur7", "0", "0", "0", "0", "0", "0")
    assert out.returncode == 2 and "ModelError" in out.stderr and "ur5e" in out.stderr
