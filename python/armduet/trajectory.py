"""A planned trajectory as Python sees it: the set points' arrays, the summary,
the inputs, and the CSV file format."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet import outputs
from armduet._core import Payload
from armduet.limits import Limits

#: Column names of the trajectory CSV, in order, with their units.
CSV_COLUMNS: list[tuple[str, str]] = (
    [("k", "1"), ("t", "s"), ("lambda", "1"), ("length", "m")]
    + [(n, "m") for n in ("px", "py", "pz")]
    + [(n, "rad") for n in ("alpha", "beta", "gamma")]
    + [(n, "m/s") for n in ("vx", "vy", "vz")]
    + [(n, "rad/s") for n in ("wx", "wy", "wz")]
    + [(n, "m/s^2") for n in ("vdx", "vdy", "vdz")]
    + [(n, "rad/s^2") for n in ("wdx", "wdy", "wdz")]
    + [(f"q{i}", "rad") for i in range(1, 7)]
    + [(f"qd{i}", "rad/s") for i in range(1, 7)]
    + [(f"qdd{i}", "rad/s^2") for i in range(1, 7)]
    + [(f"jerk{i}", "rad/s^3") for i in range(1, 7)]
    + [(f"tau{i}", "N m") for i in range(1, 7)]
    + [("phase", "acceleration|deceleration|relaxation|dwell"), ("segment", "1")]
)


@dataclass
class Trajectory:
    """Set points at every servo instant k = 0 .. N-1 (arrays of N rows), SI units.

    Attributes mirror the CSV columns: ``k``, ``t`` (s), ``lam`` (lambda on the
    set point's segment), ``length`` (traveled length, m), ``p`` (N, 3) m,
    ``euler`` (N, 3) rad, ``v``/``omega`` (N, 3) m/s, rad/s, ``vdot``/``omegadot``,
    ``q``, ``qd``, ``qdd``, ``jerk``, ``tau`` (N, 6), ``phase`` (list of str).
    """

    native: Any
    waypoints: NDArray[np.float64]
    limits: Limits
    orientation: str = "euler"
    payload: Payload | None = None
    robot_name: str = "PUMA 560"
    method: str = "optimal"
    relaxation: str = "stop"
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_") or name in ("native",):
            raise AttributeError(name)
        if name in self._cache:
            return self._cache[name]
        value = getattr(self.native, name)
        self._cache[name] = value
        return value

    def __len__(self) -> int:
        return len(self.native)

    def __repr__(self) -> str:
        return repr(self.native)

    @property
    def period(self) -> float:
        """Servo period T (s)."""
        return float(self.native.period)

    @property
    def duration(self) -> float:
        """Duration (s): the last set point's time."""
        return float(self.native.t[-1])

    def summary(self) -> dict[str, Any]:
        """Duration, break points, final-search-point errors (Tables 6.3, 6.4),
        relaxation count, bound use per joint and where each binds, the
        verifier's findings, compute time, and the inputs."""
        s = self.native.summary()
        s["inputs"] = self.inputs()
        return s

    def inputs(self) -> dict[str, Any]:
        """Everything needed to re-check this trajectory independently."""
        return {
            "robot": self.robot_name,
            "waypoints": self.waypoints.tolist(),
            "waypoint_units": "x, y, z in m; alpha, beta, gamma in rad",
            "orientation": self.orientation,
            "period_s": self.period,
            "method": self.method,
            "relaxation": self.relaxation,
            "rest_after": not (self.method == "thesis" and self.relaxation == "printed"),
            "limits": self.limits.to_dict(),
            "payload": None
            if self.payload is None
            else {
                "mass": self.payload.mass,
                "com": self.payload.com.tolist(),
                "inertia": self.payload.inertia.tolist(),
            },
        }

    def to_csv(self, path: str | Path) -> Path:
        """Writes one row per set point (columns :data:`CSV_COLUMNS`, 17
        significant digits so that values read back exactly) and a sidecar
        ``<path>.json`` with the units of every column and the inputs. Each
        file is written atomically (:mod:`armduet.outputs`); a NaN or infinite
        value raises :class:`armduet.OutputError` naming it, and nothing is written."""
        path = Path(path)
        blocks = [
            self.k[:, None],
            self.t[:, None],
            self.lam[:, None],
            self.length[:, None],
            self.p,
            self.euler,
            self.v,
            self.omega,
            self.vdot,
            self.omegadot,
            self.q,
            self.qd,
            self.qdd,
            self.jerk,
            self.tau,
        ]
        numeric = np.hstack(blocks)
        columns = [c for c, _ in CSV_COLUMNS]
        outputs.check_finite(str(path), columns, numeric)
        sidecar_text = outputs.json_text(
            {"columns": dict(CSV_COLUMNS), "inputs": self.inputs()}, f"{path}.json"
        )
        outputs.write_csv(
            path,
            columns,
            (
                [f"{int(row[0])}", *row[1:].tolist(), phase, int(seg)]
                for row, phase, seg in zip(numeric, self.phase, self.segment)
            ),
        )
        outputs.write_text(path.with_name(path.name + ".json"), sidecar_text)
        return path
