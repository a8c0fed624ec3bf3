"""Every random number of a training run comes from numpy SeedSequences keyed by (run seed, iteration,
sample), so results do not depend on the number of workers or how work is chunked."""

from __future__ import annotations

import numpy as np

# First spawn-key word: what the seeds are for. Each purpose is its own stream, so match seeds are held
# out from every training and test seed.
_NOISE, _EPISODE, _TEST, _TEAM_NOISE, _POOL, _MATCH = 0, 1, 2, 3, 4, 5


def noise_seed_sequence(run_seed: int, iteration: int) -> np.random.SeedSequence:
    """What the optimizer's ask() draws the population's noise seeds from."""
    return np.random.SeedSequence(run_seed, spawn_key=(_NOISE, iteration))


def episode_seeds(run_seed: int, iteration: int, sample: int, episodes: int) -> list[int]:
    """The engine seeds of the `episodes` episodes that score one sample."""
    state = np.random.SeedSequence(run_seed, spawn_key=(_EPISODE, iteration, sample)).generate_state(episodes, np.uint64)
    return [int(s) for s in state]


def test_seeds(run_seed: int, episodes: int) -> list[int]:
    """Fixed seeds for test evaluations of the mean policy, the same at every iteration."""
    state = np.random.SeedSequence(run_seed, spawn_key=(_TEST,)).generate_state(episodes, np.uint64)
    return [int(s) for s in state]


def team_noise_seed_sequence(run_seed: int, iteration: int, team: int) -> np.random.SeedSequence:
    """Co-evolution: team `team`'s (its index in the mission) noise seeds, independent of every other team's."""
    return np.random.SeedSequence(run_seed, spawn_key=(_TEAM_NOISE, iteration, team))


def pool_generator(run_seed: int, iteration: int) -> np.random.Generator:
    """Co-evolution: which samples play an opponent-pool member at this iteration, and which member."""
    return np.random.default_rng(np.random.SeedSequence(run_seed, spawn_key=(_POOL, iteration)))


def match_seeds(seed: int, episodes: int) -> list[int]:
    """The engine seeds of a swarm-match: a stream no training run draws from."""
    state = np.random.SeedSequence(seed, spawn_key=(_MATCH,)).generate_state(episodes, np.uint64)
    return [int(s) for s in state]
