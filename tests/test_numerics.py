"""The core's numerics the Python layer uses instead of numpy copies
(crates/armduet-py/src/numerics.rs), each against the numpy formula it
replaced, on seeded random input."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import armduet
from armduet import _core, collision
from armduet.geometry import arm_geometry

RNG_SEED = 20261217


def test_path_lengths_and_points_match_numpy() -> None:
    rng = np.random.default_rng(RNG_SEED)
    v = rng.uniform(-1.0, 1.0, size=(9, 3))
    v[4] = v[3]  # a zero-length segment
    cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(v, axis=0), axis=1))])
    # 1e-15 m: the same sums in another order, on lengths of a few metres.
    np.testing.assert_allclose(collision.path_lengths(v), cum, rtol=0, atol=1e-15)
    s = np.array([[-1.0, 0.0, 0.3], [cum[3], cum[5] + 0.01, 99.0]])
    pts = collision.point_at_length(v, s)
    assert pts.shape == (2, 3, 3)
    for idx in np.ndindex(s.shape):
        x = min(max(s[idx], 0.0), cum[-1])
        j = min(max(int(np.searchsorted(cum, x, side="right")) - 1, 0), len(v) - 2)
        seg = cum[j + 1] - cum[j]
        lam = 0.0 if seg == 0 else (x - cum[j]) / seg
        np.testing.assert_allclose(pts[idx], v[j] + (v[j + 1] - v[j]) * lam, rtol=0, atol=1e-15)
    with pytest.raises(armduet.InvalidInputError, match="vertices"):
        collision.path_lengths(np.zeros((0, 3)))


def test_resample_lengths_is_np_interp_at_rest_outside() -> None:
    rng = np.random.default_rng(RNG_SEED)
    lengths = np.cumsum(rng.uniform(0.0, 0.01, size=50))
    out = _core.resample_lengths(lengths, 0.01, 0.23, 0.007, 0.0, 120)
    times = 0.0 + np.arange(120) * 0.007
    own = 0.23 + np.arange(50) * 0.01
    # 1e-15 m: the interpolation weight computed as (t - start) / T instead of
    # from the sample times, a few roundings on lengths below 1 m.
    np.testing.assert_allclose(out, np.interp(times, own, lengths), rtol=0, atol=1e-15)
    with pytest.raises(armduet.Error, match="lengths"):
        _core.resample_lengths([], 0.01, 0.0, 0.01, 0.0, 3)


def test_chord_deviation_of_accelerations_is_the_sampled_bound() -> None:
    rng = np.random.default_rng(RNG_SEED)
    acc = rng.normal(size=(40, 3))
    jerk = float(np.max(np.linalg.norm(np.diff(acc, axis=0) / 0.01, axis=1)))
    expected = collision.chord_deviation_from_samples(0.01, acc, jerk)
    # 1e-18 m: |a1 - a0| / T against |(a1 - a0) / T|, one rounding on a bound of ~1e-5 m.
    assert abs(_core.chord_deviation_of_accelerations(0.01, acc) - expected) < 1e-18
    one = np.array([[1.0, 2.0, 2.0]])
    assert _core.chord_deviation_of_accelerations(0.01, one) == collision.chord_deviation_from_samples(
        0.01, one, 0.0
    )


def test_tracking_errors_match_the_rotation_angle_formula() -> None:
    rng = np.random.default_rng(RNG_SEED)
    robot = armduet.Puma560()
    lim = np.asarray(robot.joint_limits)
    q_ref = rng.uniform(lim[:, 0] * 0.8, lim[:, 1] * 0.8, size=(200, 6))
    q = q_ref + rng.normal(scale=1e-3, size=q_ref.shape)
    perr, oerr = _core.tracking_errors(robot, q, q_ref)
    pose, pose_n = robot.fk(q, check_range=False), robot.fk(q_ref, check_range=False)
    np.testing.assert_allclose(
        perr, np.linalg.norm(pose[:, :3, 3] - pose_n[:, :3, 3], axis=1), rtol=0, atol=1e-15
    )
    rel = np.einsum("nij,nkj->nik", pose[:, :3, :3], pose_n[:, :3, :3])
    arccos = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))
    # 1e-11 rad: arccos of (trace - 1) / 2 loses digits near 0 (an error of ~1e-16 in the
    # cosine is ~1e-16 / theta in the angle, theta ~ 1e-3 here); the core takes the
    # angle from the rotation's log (atan2), which keeps them.
    np.testing.assert_allclose(oerr, arccos, rtol=0, atol=1e-11)
    with pytest.raises(armduet.InvalidInputError, match="q_ref"):
        _core.tracking_errors(robot, q, q_ref[:-1])


def test_link_tracking_error_is_the_largest_end_point_displacement() -> None:
    """The core's link tracking error against the numpy formula it replaced in
    armduet.control.link_tracking_error: the largest |executed - planned| over
    instants, parts and both axis ends, the parts posed by ArmGeometry.pose."""
    rng = np.random.default_rng(RNG_SEED)
    for robot, geometry in (
        (armduet.Puma560(), _core.ArmGeometry.puma560().with_tool_capsule([0, 0, 0.05], [0, 0, 0.2], 0.04)),
        (armduet.arm("ur5e"), arm_geometry(armduet.arm("ur5e"), None, None)),
    ):
        lim = np.asarray(robot.joint_limits)
        q_ref = rng.uniform(lim[:, 0] * 0.8, lim[:, 1] * 0.8, size=(300, 6))
        q = q_ref + rng.normal(scale=2e-3, size=q_ref.shape)
        base = np.eye(4)
        base[:3, :3] = armduet.rotation_from_euler([0.1, -0.2, 2.0])
        base[:3, 3] = [0.3, 1.1, 0.05]
        executed = geometry.pose(robot.link_frames(q, check_range=False), base)
        planned = geometry.pose(robot.link_frames(q_ref, check_range=False), base)
        expected = max(
            float(np.sqrt(np.max(np.sum((executed[k] - planned[k]) ** 2, axis=-1)))) for k in ("a", "b")
        )
        # Exact: both sides pose the parts with the same core code and take the same
        # three squares in the same order, and sqrt is correctly rounded and monotone
        # (the largest norm is the sqrt of the largest squared norm).
        assert _core.link_tracking_error(robot, geometry, q, q_ref, base=base) == expected
        assert expected > 1e-4  # the perturbation really moved the parts
    assert _core.link_tracking_error(robot, geometry, q_ref, q_ref) == 0.0
    with pytest.raises(armduet.InvalidInputError, match="q_ref"):
        _core.link_tracking_error(robot, geometry, q, q_ref[:-1])


def test_jacobian_condition_is_numpys() -> None:
    rng = np.random.default_rng(RNG_SEED)
    robot = armduet.Puma560()
    lim = np.asarray(robot.joint_limits)
    for q in rng.uniform(lim[:, 0], lim[:, 1], size=(50, 6)):
        j = robot.jacobian(q)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            expected = np.linalg.cond(j)
        # 1e-9 relative: two SVDs (nalgebra, LAPACK) of a 6x6 matrix agree to a few
        # roundings times the condition number, which stays below ~1e5 for random q.
        assert _core.jacobian_condition(j) == pytest.approx(expected, rel=1e-9)
    with pytest.raises(armduet.InvalidInputError, match="jacobian"):
        _core.jacobian_condition(np.eye(5))


def test_the_old_resolution_name_is_an_alias_of_resolve() -> None:
    import sys

    import armduet.resolve

    sys.modules.pop("armduet.resolution", None)
    with pytest.warns(DeprecationWarning, match="armduet.resolve"):
        import armduet.resolution as old
    import armduet.resolution.cell as old_cell

    assert old.resolve is armduet.resolve.resolve
    assert old_cell is armduet.resolve.cell
    assert old._check is armduet.resolve.final_check


def test_detour_poses_interpolate_euler_angles_by_the_length_travelled() -> None:
    from armduet.workcell import detour_poses

    rng = np.random.default_rng(RNG_SEED)
    start = np.concatenate([rng.uniform(-0.5, 0.5, 3), rng.uniform(-np.pi, np.pi, 3)])
    end = np.concatenate([rng.uniform(-0.5, 0.5, 3), rng.uniform(-np.pi, np.pi, 3)])
    inner = rng.uniform(-0.5, 0.5, size=(5, 3))
    pts = np.vstack([start[:3], inner, end[:3]])
    poses = detour_poses(start, end, pts)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    frac = np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()
    # The formula the Python layer used before the core held it. Below nine
    # points numpy sums the lengths in the core's order, so the angles agree to
    # the last bit; 1e-15 rad allows one rounding of the fraction.
    for p, pose, f in zip(pts[1:-1], poses[1:-1], frac[1:-1]):
        np.testing.assert_array_equal(pose[:3], p)
        np.testing.assert_allclose(pose[3:], start[3:] + f * (end[3:] - start[3:]), rtol=0, atol=1e-15)
    np.testing.assert_array_equal(poses[0], start)
    np.testing.assert_array_equal(poses[-1], end)
    # Projection: a point over the line's middle takes the middle orientation.
    middle = (start[:3] + end[:3]) / 2
    e = np.asarray(_core.detour_orientations(start, end, middle[None, :], "projection"))
    np.testing.assert_allclose(e, (start[3:] + end[3:]) / 2, rtol=0, atol=1e-15)
    with pytest.raises(armduet.InvalidInputError, match="rule"):
        _core.detour_orientations(start, end, pts, "angle")
