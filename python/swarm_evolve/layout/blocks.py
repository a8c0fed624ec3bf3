"""The two kinds of block a member vector is cut into.

A weights block is one network's flat parameter vector (docs/observations.md, The network: its order), given to the engine as float32.
A gains block holds tunable plugin parameters. Each gain is stored in the vector *in units of its scale*
(x = value / scale), so one σ perturbs every gain by a comparable relative amount and sits beside network
weights of order 1; decoding multiplies by the scale and clips to the gain's bounds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)  # holds an array
class WeightBlock:
    """The weights of the compiled network `policy` (a copy's own network when the layout splits copies)."""

    name: str
    policy: str
    initial: np.ndarray  # float32, the network's seeded initialisation

    @property
    def size(self) -> int:
        return int(self.initial.size)


@dataclass(frozen=True)
class GainTarget:
    """One plugin parameter of one entity group: entities[entity].<slot>.<param>."""

    entity: int
    slot: str   # the group's plugin field: one of mission.schema.SLOTS
    param: str

    def key(self) -> str:
        return f"entities[{self.entity}].{self.slot}.{self.param}"


@dataclass(frozen=True)
class Gain:
    """One tunable value, written to every target (a team-wide gain sets each of the team's groups)."""

    name: str                        # e.g. "blue.controller.heading_kp"
    targets: tuple[GainTarget, ...]
    initial: float                   # the mission's value, physical units
    lo: float
    hi: float
    scale: float

    def decode(self, x: float) -> float:
        """The physical value of vector entry `x`: scaled, then clipped to the bounds."""
        return float(min(max(np.float64(x) * self.scale, self.lo), self.hi))


@dataclass(frozen=True)
class GainBlock:
    name: str
    gains: tuple[Gain, ...]

    @property
    def size(self) -> int:
        return len(self.gains)

    @property
    def initial(self) -> np.ndarray:
        return np.array([g.initial / g.scale for g in self.gains], dtype=np.float64)
