"""Fitness shaping S(J): plain functions of a population's fitness vector (maximized).

Rank-based shaping makes an update invariant to monotone transforms of J and blunts outliers
(Salimans et al. 2017; Wierstra et al. 2014, "fitness shaping").
"""

from __future__ import annotations

import numpy as np


def check_fitness(fitness: np.ndarray) -> np.ndarray:
    """Fitness as a 1-D float64 array, or ValueError naming the non-finite entries."""
    f = np.asarray(fitness, dtype=np.float64)
    if f.ndim != 1:
        raise ValueError(f"fitness must be a 1-D array, got shape {f.shape}")
    if not np.all(np.isfinite(f)):
        bad = np.flatnonzero(~np.isfinite(f))
        raise ValueError(f"fitness must be finite; non-finite values at indices {bad[:10].tolist()}")
    return f


def average_ranks(fitness: np.ndarray) -> np.ndarray:
    """0-based ranks (0 = lowest); tied values share the mean of the ranks they span.

    Averaging ties, rather than breaking them by position, keeps the result independent of the order
    in which members were listed: shaping then commutes with any permutation of the population.
    """
    f = check_fitness(fitness)
    n = f.size
    order = np.argsort(f, kind="stable")
    sorted_f = f[order]
    # Start index of each run of equal values in sorted order, and the run each position belongs to.
    starts = np.flatnonzero(np.concatenate(([True], sorted_f[1:] != sorted_f[:-1])))
    ends = np.concatenate((starts[1:], [n]))
    run_of = np.repeat(np.arange(starts.size), ends - starts)
    ranks = np.empty(n, dtype=np.float64)
    ranks[order] = 0.5 * (starts + ends - 1)[run_of]
    return ranks


def centered_ranks(fitness: np.ndarray) -> np.ndarray:
    """Ranks mapped linearly onto [−0.5, 0.5] (lowest → −0.5, highest → +0.5), ties averaged.

    This is the ES shaping of Salimans et al. 2017; it sums to zero, so it also acts as a baseline.
    A population of one (or all-equal fitness) gets all zeros.
    """
    f = check_fitness(fitness)
    if f.size < 2:
        return np.zeros_like(f)
    return average_ranks(f) / (f.size - 1) - 0.5


# From the N 300 grid in docs/tuning.md (issue #31, base_attack_small): with step 1, β 2 level with the next
# best cell over three run seeds (β 4 before that grid).
DEFAULT_GASS_BETA = 2.0


def exp_centered_ranks(fitness: np.ndarray, beta: float = DEFAULT_GASS_BETA) -> np.ndarray:
    """GASS shaping w = exp(β · centered_rank(J)), in [e^{−β/2}, e^{β/2}].

    GASS (Fan et al. 2018, Alg. 1; Zhou & Hu 2014) requires S positive, nondecreasing and bounded
    with its lower bound away from 0; this satisfies all three, and β sets the selection pressure
    (β → 0 weights every member equally and the update vanishes; larger β acts more like CEM's elites).
    The ratio of the best weight to the worst is e^β, whatever the scale of J.
    """
    if not np.isfinite(beta) or beta <= 0:
        raise ValueError(f"beta must be a finite number > 0, got {beta!r}")
    return np.exp(beta * centered_ranks(fitness))
