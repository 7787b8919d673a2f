"""Shared fixtures: seeded random states inside the PUMA 560's joint ranges."""

from __future__ import annotations

import numpy as np
import pytest

import armduet


@pytest.fixture(scope="session")
def robot() -> armduet.Arm:
    return armduet.Puma560()


@pytest.fixture(scope="session")
def random_states(robot: armduet.Arm) -> dict[str, np.ndarray]:
    """1,000 seeded states (q in range, qd within +-2 rad/s, qdd within +-5 rad/s^2)."""
    rng = np.random.default_rng(20261213)
    lim = robot.joint_limits
    n = 1000
    return {
        "q": rng.uniform(lim[:, 0], lim[:, 1], size=(n, 6)),
        "qd": rng.uniform(-2.0, 2.0, size=(n, 6)),
        "qdd": rng.uniform(-5.0, 5.0, size=(n, 6)),
    }


@pytest.fixture(scope="session")
def resolved_scenario():
    """Plans and resolves a built-in scenario once per session (conflict
    resolution replans many times; several test modules look at the same result)."""
    from armduet import resolve, workcell

    cache: dict = {}

    def get(name: str):
        if name not in cache:
            cell = workcell.load_scenario(workcell.builtin_scenarios()[name])
            # As `armduet plan`: robots that may change their path go around fixed obstacles.
            plans = cell.plan_all(avoid_obstacles=True)
            cache[name] = (cell, plans, resolve.resolve(cell, plans))
        return cache[name]

    return get


# The fuzz harness (tests/test_fuzz_*.py): one sandboxed worker per test module,
# and a valid trajectory CSV and sidecar to damage.


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory: pytest.TempPathFactory):
    from fuzz_harness import Sandbox

    box = Sandbox(tmp_path_factory.mktemp("fuzz"))
    yield box
    box.close()


@pytest.fixture(scope="module")
def trajectory_files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, bytes]:
    """A valid trajectory CSV and sidecar (the 2 cm line), to damage."""
    from fuzz_blocks import SHORT_END, START

    folder = tmp_path_factory.mktemp("traj")
    traj = armduet.plan_line(armduet.Puma560(), START, SHORT_END)
    traj.to_csv(folder / "t.csv")
    return {"csv": (folder / "t.csv").read_bytes(), "json": (folder / "t.csv.json").read_bytes()}
