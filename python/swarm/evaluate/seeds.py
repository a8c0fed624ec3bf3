"""Every random number of a training run comes from numpy SeedSequences keyed by (run seed, iteration,
sample), so results do not depend on the number of workers or how work is chunked."""

from __future__ import annotations

import numpy as np

_NOISE, _EPISODE, _TEST = 0, 1, 2  # first spawn-key word: what the seeds are for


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
