"""Exceptions defined in Python, under :class:`armduet.Error` like the core's."""

from __future__ import annotations

from armduet import _core


class ScenarioError(_core.ParameterError):
    """A scenario file is missing a key, has a wrong value, or describes an impossible cell (names file and key)."""


class LimitsError(_core.ParameterError):
    """A limits file or value is missing, malformed or non-positive (names the key)."""


class ObstacleError(_core.ConflictError):
    """A robot's planned motion hits a fixed obstacle of the workcell.

    Attributes: ``robot`` (its name), ``move`` (1-based), ``part`` (the
    link, tool or wrist sphere, e.g. ``"link3"``), ``obstacle`` (its name),
    ``lam`` (the path ratio lambda on the move's segment ``segment`` where the
    least distance occurs), ``time`` (s, within the move), ``penetration``
    (m: how far the part reaches into the obstacle, or falls short of the
    required clearance, at that set point; positive)."""

    def __init__(
        self,
        message: str,
        *,
        robot: str,
        move: int,
        part: str,
        obstacle: str,
        lam: float,
        segment: int,
        time: float,
        penetration: float,
    ) -> None:
        super().__init__(message)
        self.robot = robot
        self.move = move
        self.part = part
        self.obstacle = obstacle
        self.lam = lam
        self.segment = segment
        self.time = time
        self.penetration = penetration


class InputFileError(_core.InvalidInputError):
    """A file cannot be read as what it should be: missing, a folder, not a regular file, unreadable,
    binary, not UTF-8, too large, truncated or malformed (names the file and the line, column or key)."""


class OutputError(_core.Error):
    """An output cannot be written: the path is of the wrong kind (a folder where a file goes, or the
    reverse) or not writable, or a value to write is NaN or infinite (names the path and the quantity).
    Nothing at the output path has changed when it is raised."""


class SimulationError(_core.Error):
    """The simulated plant became unstable (MuJoCo reported NaN, infinite or huge accelerations,
    velocities or positions): names the time, the robot's degree of freedom and MuJoCo's warning."""
