"""One team's opponent pool: frozen snapshots of its past means, which the other team's samples may play.

The pool is part of a co-evolution run's state: its vectors and the iterations they were taken at go into
the checkpoint, and which member a sample plays is drawn from the run's seeds, so a resumed run draws the
same members as one that never stopped.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

SAMPLING = ("uniform", "recent")


@dataclass(frozen=True)
class PoolConfig:
    prob: float = 0.0          # p: a sample plays a pool member instead of the current opponent; 0 = the paper
    every: int = 5             # K: a snapshot of each team's mean joins its pool every K iterations
    size: int = 10             # the newest `size` snapshots are kept
    sampling: str = "uniform"  # uniform, or recent: the j-th oldest of n weighs j, so newer ones play more

    def check(self) -> "PoolConfig":
        from swarm_evolve.train.config import ConfigError

        if isinstance(self.prob, bool) or not isinstance(self.prob, (int, float)) or not 0.0 <= self.prob <= 1.0:
            raise ConfigError(f"pool_prob: expected a number from 0 to 1, got {self.prob!r}")
        for key in ("every", "size"):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise ConfigError(f"pool_{key}: expected a positive integer, got {value!r}")
        if self.sampling not in SAMPLING:
            raise ConfigError(f"pool_sampling: expected one of {', '.join(SAMPLING)}, got {self.sampling!r}")
        return PoolConfig(float(self.prob), self.every, self.size, self.sampling)


class OpponentPool:
    def __init__(self, dim: int, config: PoolConfig):
        self.config = config
        self.vectors = np.empty((0, dim))
        self.iterations = np.empty((0,), dtype=np.int64)

    def __len__(self) -> int:
        return len(self.iterations)

    def add(self, iteration: int, mean: np.ndarray) -> None:
        self.vectors = np.concatenate([self.vectors, np.asarray(mean, dtype=np.float64)[None, :]])[-self.config.size:]
        self.iterations = np.append(self.iterations, np.int64(iteration))[-self.config.size:]

    def weights(self) -> np.ndarray:
        n = len(self)
        w = np.ones(n) if self.config.sampling == "uniform" else np.arange(1, n + 1, dtype=np.float64)
        return w / w.sum()

    def draw(self, rng: np.random.Generator) -> int | None:
        """Whether a sample plays this pool (probability p) and, if so, which member; None when it does not.
        Both random numbers are drawn whatever the outcome, so one sample's draw never shifts the next one's."""
        plays, pick = rng.random(), rng.random()
        if not len(self) or plays >= self.config.prob:
            return None
        return int(min(np.searchsorted(np.cumsum(self.weights()), pick, side="right"), len(self) - 1))

    def state(self, prefix: str) -> dict[str, np.ndarray]:
        return {f"{prefix}/vectors": self.vectors.copy(), f"{prefix}/iterations": self.iterations.copy()}

    def load(self, prefix: str, state: dict) -> None:
        vectors, iterations = state[f"{prefix}/vectors"], state[f"{prefix}/iterations"]
        if vectors.ndim != 2 or vectors.shape[1] != self.vectors.shape[1] or len(vectors) != len(iterations):
            raise ValueError(f"{prefix}: pool of shape {vectors.shape} does not fit ({self.vectors.shape[1]} values)")
        self.vectors, self.iterations = vectors.astype(np.float64), iterations.astype(np.int64)
