"""Populations of perturbed parameter vectors, rebuilt from integer noise seeds.

Every optimizer in this package samples members of the form

    θ_i = μ + σ ⊙ (s_i · ε_i),    ε_i = N(0, I) drawn from the generator seeded by noise_seeds[i],

so a process-pool worker can rebuild member i from (μ, σ, seed_i, s_i) and the noise never travels.
Mirrored sampling (ε, −ε) is the same seed listed twice with signs +1 and −1.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


def make_noise(seed: int, size: int) -> np.ndarray:
    """The standard-normal noise vector of one member: a pure function of (seed, size)."""
    return np.random.default_rng(np.random.SeedSequence(int(seed))).standard_normal(size)


def make_member(center: np.ndarray, sigma: np.ndarray | float, seed: int, sign: float) -> np.ndarray:
    """θ = μ + σ ⊙ (sign · ε(seed)); what a worker calls to rebuild a member without the noise shipped.

    The operation order matches ``Population.members`` so both give the same bits.
    """
    center = np.asarray(center, dtype=np.float64)
    sigma = np.asarray(sigma, dtype=np.float64)
    return center + sigma * (np.float64(sign) * make_noise(seed, center.size))


def make_chain_member(origin: np.ndarray, sigma: np.ndarray | float, chain) -> np.ndarray:
    """θ = θ_0 + Σ_j σ ⊙ ε(seed_j), one mutation per seed of the chain, in chain order (the Deep GA's
    encoding, Such et al. 2017 Sec. 3): what a worker calls to rebuild a GA genome from its seeds.

    ``origin`` may instead be an ancestor's decoded θ with ``chain`` the seeds it lacks: the sum runs in
    chain order, one rounding per term, so resuming from a prefix gives the bits of decoding from θ_0
    (evaluate/chain_cache.py relies on it)."""
    theta = np.asarray(origin, dtype=np.float64).copy()
    sigma = np.asarray(sigma, dtype=np.float64)
    for seed in chain:
        theta = theta + sigma * make_noise(seed, theta.size)
    return theta


@dataclass(eq=False)
class Population:
    """One generation: the sampling center and scale plus one (noise seed, sign) pair per member."""

    center: np.ndarray
    sigma: np.ndarray
    noise_seeds: np.ndarray
    signs: np.ndarray
    # The optimizer's tell needs the noise again; caching it avoids regenerating every row twice.
    _noise: np.ndarray | None = field(default=None, init=False, repr=False)

    # True when members can be rebuilt from (center, sigma, seed, sign) alone (see ExplicitPopulation).
    seeded = True

    def __post_init__(self) -> None:
        self.center = np.asarray(self.center, dtype=np.float64)
        self.sigma = np.asarray(self.sigma, dtype=np.float64)
        self.noise_seeds = np.asarray(self.noise_seeds, dtype=np.uint64)
        self.signs = np.asarray(self.signs, dtype=np.float64)
        if self.center.ndim != 1:
            raise ValueError(f"center must be a 1-D array, got shape {self.center.shape}")
        if self.sigma.shape not in ((), self.center.shape):
            raise ValueError(f"sigma must be a scalar or shape {self.center.shape}, got {self.sigma.shape}")
        if self.noise_seeds.ndim != 1 or self.signs.shape != self.noise_seeds.shape:
            raise ValueError(
                f"noise_seeds and signs must be 1-D of equal length, got {self.noise_seeds.shape} "
                f"and {self.signs.shape}"
            )
        if not np.all(np.abs(self.signs) == 1.0):
            raise ValueError("signs must all be +1 or -1")

    def __len__(self) -> int:
        return int(self.noise_seeds.size)

    def __getstate__(self) -> dict:
        # A population pickled to a worker must stay small: drop the cached (N, P) noise.
        state = dict(self.__dict__)
        state["_noise"] = None
        return state

    @property
    def dim(self) -> int:
        return int(self.center.size)

    def noise_matrix(self) -> np.ndarray:
        """(N, P) array of the signed noise s_i · ε_i; each distinct seed is generated once."""
        if self._noise is None:
            unique, inverse = np.unique(self.noise_seeds, return_inverse=True)
            rows = np.stack([make_noise(s, self.dim) for s in unique]) if unique.size else np.empty((0, self.dim))
            self._noise = self.signs[:, None] * rows[inverse]
        return self._noise

    def seed_groups(self):
        """Yields (member indices, ε) once per distinct noise seed, in ascending seed order.

        Mirrored members share a seed, so a pair's noise is generated once; member i's signed noise is
        signs[i] · ε. Streaming over seeds lets an update accumulate its sums without the (N, P) matrix
        (170 MB at the paper's N 300, P 71,003, and writing it costs more than the rest of the update).
        A cached matrix is reused: its row times its sign is ε exactly, so the sums keep their bits.
        """
        unique, inverse = np.unique(self.noise_seeds, return_inverse=True)
        for j, seed in enumerate(unique):
            members = np.flatnonzero(inverse == j)
            if self._noise is not None:
                first = members[0]
                yield members, np.float64(self.signs[first]) * self._noise[first]
            else:
                yield members, make_noise(seed, self.dim)

    def weighted_noise_sum(self, weights: np.ndarray) -> np.ndarray:
        """Σ_i weights_i · s_i · ε_i, streamed per seed (``seed_groups``), so the result is deterministic."""
        weights = np.asarray(weights, dtype=np.float64)
        if weights.shape != self.noise_seeds.shape:
            raise ValueError(f"weights must have shape {self.noise_seeds.shape}, got {weights.shape}")
        if self._noise is not None:
            return weights @ self._noise
        total = np.zeros(self.dim)
        for members, eps in self.seed_groups():
            w = float(np.sum(weights[members] * self.signs[members]))
            if w != 0.0:
                total += w * eps
        return total

    def noise(self, i: int) -> np.ndarray:
        """Signed noise s_i · ε_i of member i."""
        if self._noise is not None:
            return self._noise[i].copy()
        return np.float64(self.signs[i]) * make_noise(self.noise_seeds[i], self.dim)

    def member(self, i: int) -> np.ndarray:
        return make_member(self.center, self.sigma, self.noise_seeds[i], self.signs[i])

    def members(self) -> np.ndarray:
        """All members as one (N, P) float64 array, bit-identical to ``member(i)`` row by row."""
        return self.center[None, :] + self.sigma * self.noise_matrix()


@dataclass(eq=False)
class ExplicitPopulation(Population):
    """A population whose members were sampled by a third-party library (e.g. pycma) and must be shipped.

    ``noise_seeds`` are zeros and carry no meaning; ``seeded`` is False so evaluators know to send
    ``explicit_members`` rows instead of seeds. ``noise(i)`` is the standardized offset (θ_i − μ) / σ.
    """

    explicit_members: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))

    seeded = False

    def __post_init__(self) -> None:
        super().__post_init__()
        self.explicit_members = np.asarray(self.explicit_members, dtype=np.float64)
        if self.explicit_members.shape != (len(self), self.dim):
            raise ValueError(
                f"explicit_members must have shape {(len(self), self.dim)}, got {self.explicit_members.shape}"
            )

    def noise_matrix(self) -> np.ndarray:
        return (self.explicit_members - self.center[None, :]) / self.sigma

    def noise(self, i: int) -> np.ndarray:
        return self.noise_matrix()[i]

    def seed_groups(self):
        # No shared seeds: every member is its own group, its standardized offset as ε (signs are +1).
        rows = self.noise_matrix()
        for i in range(len(self)):
            yield np.array([i]), rows[i]

    def member(self, i: int) -> np.ndarray:
        return self.explicit_members[i].copy()

    def members(self) -> np.ndarray:
        return self.explicit_members.copy()


@dataclass(eq=False)
class ChainPopulation(Population):
    """A genetic algorithm's generation: member i is its chain of mutation seeds applied to the origin
    ``center`` (``make_chain_member``), so workers receive seed chains, never vectors.

    ``noise_seeds`` hold each chain's last seed (0 for the empty chain) and carry no meaning of their own;
    the noise-sum methods of ``Population`` do not apply to it."""

    chains: tuple = ()

    def __post_init__(self) -> None:
        super().__post_init__()
        self.chains = tuple(tuple(int(s) for s in chain) for chain in self.chains)
        if len(self.chains) != len(self):
            raise ValueError(f"chains has {len(self.chains)} entries but the population has {len(self)} members")

    def noise_matrix(self) -> np.ndarray:
        raise TypeError("a GA population has no noise matrix; rebuild members with member(i)")

    def seed_groups(self):
        raise TypeError("a GA population has no per-member noise; rebuild members with member(i)")

    def noise(self, i: int) -> np.ndarray:
        raise TypeError("a GA population has no per-member noise; rebuild members with member(i)")

    def member(self, i: int) -> np.ndarray:
        return make_chain_member(self.center, self.sigma, self.chains[i])

    def members(self) -> np.ndarray:
        return np.stack([self.member(i) for i in range(len(self))])
