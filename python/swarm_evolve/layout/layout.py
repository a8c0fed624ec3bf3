"""`Layout`: how one member vector is cut into named blocks, and back.

    vector = layout.initial()                 # every block's starting values, concatenated
    blocks = layout.unflatten(vector)         # {block name: view of its slice}
    vector = layout.flatten(blocks)           # the inverse, checking names and sizes
    layout.policies(vector)                   # {compiled network: float32 weights}, as Simulator.run takes
    layout.gain_values(vector)                # {GainTarget: physical value}, as Simulator.run's gains take them

Blocks sit in the vector in the order they are listed; nothing else is stored, so a layout of one weights
block is exactly today's policy vector.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from swarm_evolve.layout.blocks import GainBlock, GainTarget, WeightBlock
from swarm_evolve.mission import MissionSpec


class LayoutError(ValueError):
    """Blocks or a vector that do not fit a layout; the message names the block and both sizes."""


@dataclass(frozen=True, eq=False)  # blocks hold arrays; a layout is compared by identity
class Layout:
    blocks: tuple[WeightBlock | GainBlock, ...]
    mission: MissionSpec  # what the engine compiles: the mission with any network copies split out

    def __post_init__(self):
        names = [b.name for b in self.blocks]
        if len(set(names)) != len(names):
            raise LayoutError(f"block names repeat: {', '.join(names)}")

    @property
    def size(self) -> int:
        return sum(b.size for b in self.blocks)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.blocks)

    @property
    def has_gains(self) -> bool:
        return any(isinstance(b, GainBlock) for b in self.blocks)

    def describe(self) -> str:
        """The blocks as written in messages, e.g. 'attack[1683] + gains[2]'."""
        return " + ".join(f"{b.name}[{b.size}]" for b in self.blocks) or "(empty)"

    def slices(self):
        """(block name, its slice of the vector), in order."""
        return ((block.name, where) for block, where in self._slices())

    def _slices(self):
        start = 0
        for block in self.blocks:
            yield block, slice(start, start + block.size)
            start += block.size

    def initial(self) -> np.ndarray:
        return np.concatenate([np.asarray(b.initial, dtype=np.float64) for b in self.blocks])

    def unflatten(self, vector) -> dict[str, np.ndarray]:
        vector = self._check(vector)
        return {block.name: vector[where] for block, where in self._slices()}

    def flatten(self, blocks: Mapping[str, np.ndarray]) -> np.ndarray:
        missing = [n for n in self.names if n not in blocks]
        extra = [n for n in blocks if n not in self.names]
        if missing or extra:
            raise LayoutError(f"blocks {sorted(blocks)} do not match layout {self.describe()}"
                              + (f"; missing {', '.join(missing)}" if missing else "")
                              + (f"; unknown {', '.join(extra)}" if extra else ""))
        parts = []
        for block in self.blocks:
            part = np.asarray(blocks[block.name], dtype=np.float64).reshape(-1)
            if part.size != block.size:
                raise LayoutError(f"block '{block.name}' has {part.size} values; layout {self.describe()} "
                                  f"needs {block.size}")
            parts.append(part)
        return np.concatenate(parts)

    def policies(self, vector) -> dict[str, np.ndarray]:
        vector = self._check(vector)
        return {b.policy: vector[where].astype(np.float32) for b, where in self._slices()
                if isinstance(b, WeightBlock)}

    def gain_values(self, vector) -> dict[GainTarget, float]:
        vector = self._check(vector)
        out = {}
        for block, where in self._slices():
            if isinstance(block, GainBlock):
                for gain, x in zip(block.gains, vector[where]):
                    for target in gain.targets:
                        out[target] = gain.decode(x)
        return out

    def _check(self, vector) -> np.ndarray:
        vector = np.asarray(vector)
        if vector.shape != (self.size,):
            raise LayoutError(f"a member vector of shape {vector.shape} does not fit layout {self.describe()} "
                              f"({self.size} values)")
        return vector
