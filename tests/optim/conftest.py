"""Shared helpers for the optimizer tests: a vectorized sphere run driven by the ask/tell interface."""

import numpy as np
import pytest


def sphere_fitness(members: np.ndarray) -> np.ndarray:
    """Maximize −||x||² for every row at once."""
    return -np.einsum("ij,ij->i", members, members)


def run_sphere(opt, iterations: int, run_seed: int = 0):
    """Drive ``opt`` for ``iterations`` generations with seeds keyed by (run seed, iteration)."""
    metrics = None
    for k in range(iterations):
        pop = opt.ask(np.random.SeedSequence([run_seed, k]))
        metrics = opt.tell(pop, sphere_fitness(pop.members()))
    return metrics


@pytest.fixture
def sphere():
    return run_sphere
