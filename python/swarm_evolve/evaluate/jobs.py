"""What an evaluator is asked to run and what it returns.

A member is either rebuilt from a noise seed against its side's published search distribution
(centre + σ ⊙ (sign · ε(seed)), mirrored pairs share a seed with opposite signs), rebuilt from a GA
genome's chain of seeds against the same centre and σ (centre + Σ_j σ ⊙ ε(seed_j)), or given explicitly.
A side is a named layout (`EvaluationContext.sides`): the team being trained, or for co-evolution each
team. A job's member fills its side's blocks; its opponents fill theirs.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarm_evolve.optim import ChainPopulation


@dataclass(frozen=True)
class Distribution:
    """One side's search distribution for an iteration: published once, read by every seeded member."""

    centre: np.ndarray
    sigma: np.ndarray


@dataclass(frozen=True)
class SeededMember:
    noise_seed: int
    sign: float  # +1 or -1; 0 is the centre itself


@dataclass(frozen=True)
class ChainMember:
    chain: tuple[int, ...]  # a GA genome's mutation seeds, applied to the centre in order (optim/ga.py)


@dataclass(frozen=True)
class ExplicitMember:
    vector: np.ndarray  # float64, the side's layout size


Member = SeededMember | ChainMember | ExplicitMember


@dataclass(frozen=True)
class Opponent:
    side: str
    member: Member


@dataclass(frozen=True)
class EpisodeJob:
    index: int                 # the sample index; results carry it back
    side: str
    member: Member
    seeds: tuple[int, ...]     # one episode per seed
    opponents: tuple[Opponent, ...] = ()


@dataclass(frozen=True)
class SampleResult:
    """The episodes of one job: per-episode team scores and statistics."""

    index: int
    scores: dict[str, list[float]]  # team -> one score per episode
    stats: list[dict]               # per episode: {team: {statistic: value}}
    wall_time: float = field(default=0.0, compare=False)  # the job's share of its worker's rollout time

    def mean_score(self, team: str) -> float:
        return float(np.mean(self.scores[team]))


def population_jobs(population, seeds: list[list[int]], side: str) -> list[EpisodeJob]:
    """One job per member of an optimizer's population: seeded when the optimizer sampled it from seeds,
    explicit when a third-party library (sep-CMA) did."""
    if len(seeds) != len(population):
        raise ValueError(f"{len(seeds)} seed lists for {len(population)} samples")
    return [EpisodeJob(i, side, member, tuple(int(s) for s in seeds[i]))
            for i, member in enumerate(population_members(population))]


def population_members(population) -> list[Member]:
    """The members of an optimizer's population as jobs carry them."""
    if isinstance(population, ChainPopulation):
        return [ChainMember(chain) for chain in population.chains]
    if population.seeded:
        return [SeededMember(int(s), float(sign)) for s, sign in zip(population.noise_seeds, population.signs)]
    return [ExplicitMember(population.explicit_members[i]) for i in range(len(population))]


def population_distribution(population) -> Distribution:
    return Distribution(population.center, np.broadcast_to(population.sigma, population.center.shape))
