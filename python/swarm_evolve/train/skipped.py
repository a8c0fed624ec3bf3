"""What the optimizer is told about samples a deadline skipped (`--deadline`, Ray backend).

The optimizers need one fitness per sample, so a skipped sample gets a neutral one: the median of the
evaluated samples' fitness. With mirrored sampling (ES) a pair (2j, 2j+1) missing either member is skipped
whole: both get that median, and since fitness shaping averages tied ranks, S(J+) − S(J−) = 0 and the pair
adds nothing to the gradient. For CEM a median sample is no elite (elite fractions below one half); for
GASS it weighs exp(β · rank) near 1, the middle of the range. Given which samples were skipped, the told
fitness is deterministic.
"""

from __future__ import annotations

import numpy as np


def told_fitness(fitness: list[float | None], mirrored: bool) -> np.ndarray:
    """The fitness to tell the optimizer; None marks a skipped sample."""
    evaluated = np.array([f is not None for f in fitness], dtype=bool)
    if mirrored:
        pairs = evaluated.reshape(-1, 2).all(axis=1)
        evaluated = np.repeat(pairs, 2)
    if not evaluated.any():
        raise ValueError("every sample was skipped; there is nothing to tell the optimizer")
    values = np.array([np.nan if f is None else f for f in fitness], dtype=np.float64)
    return np.where(evaluated, values, np.median(values[evaluated]))
