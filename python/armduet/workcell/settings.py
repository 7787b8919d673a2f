"""How a workcell's conflicts are resolved (:class:`ResolveSettings`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass
class ResolveSettings:
    """How conflicts are resolved (Section 4.4): who yields (``"priority"``:
    robots in order of priority, the lower yielding to the higher; ``"auto"``:
    try orders and keep the smallest makespan; or a robot's name: it yields to
    all others), the orders the search evaluates above four robots
    (``max_orders``), the swept margin required (m), the
    thesis's delta 4 (segments of Procedure TS) and delta 5 (bisections of
    Procedure PM), the via-point allowance around a settled robot (m), and
    collision windows given directly as (t_start, t_end, length_start,
    length_end) in s and m (Section 6.4's assumed box)."""

    yield_mode: str = "priority"
    clearance: float = 0.001
    max_segments: int = 3
    bisections: int = 6
    detour_allowance: float = 0.02
    max_orders: int = 32
    windows: list[tuple[float, float, float, float]] = field(default_factory=list)
    #: Where ``clearance`` comes from: the scenario's ``[resolve].clearance``, or a default
    #: (the thesis's 1 mm for wrist spheres; for whole arms the adaptive controller's
    #: measured tracking, :data:`armduet.geometry.WHOLE_ARM_CLEARANCE`).
    clearance_source: str = "default: 1 mm (the wrist-sphere model's margin)"

    def describe(self) -> dict[str, Any]:
        return {
            "yield": self.yield_mode,
            "clearance_m": self.clearance,
            "clearance_source": self.clearance_source,
            "max_segments": self.max_segments,
            "bisections": self.bisections,
            "detour_allowance_m": self.detour_allowance,
            "max_orders": self.max_orders,
            "windows": [{"t_s": [w[0], w[1]], "length_m": [w[2], w[3]]} for w in self.windows],
        }
