"""Optimizers by name, all built with one constructor shape: Cls(x0, population=, sigma=, lr=, **options)."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable

import numpy as np

from .base import Optimizer
from .cem import CEM
from .es import ES
from .ga import GA
from .gass import GASS
from .novelty import NSES, NSRES
from .sep_cma import SepCMA

OPTIMIZERS: dict[str, type[Optimizer]] = {"es": ES, "cem": CEM, "gass": GASS, "ga": GA, "ns_es": NSES, "nsr_es": NSRES}

# pycma is optional; without it the sep-CMA-ES baseline is simply not offered.
if importlib.util.find_spec("cma") is not None:
    OPTIMIZERS["sep_cma"] = SepCMA


def make_optimizer(
    name: str,
    x0: np.ndarray,
    *,
    population: int,
    sigma: float | np.ndarray | Callable[[int], float],
    lr: float | Callable[[int], float],
    **options: object,
) -> Optimizer:
    """Build the optimizer registered as ``name``; unknown names or options raise ValueError."""
    cls = OPTIMIZERS.get(name)
    if cls is None:
        raise ValueError(f"unknown optimizer {name!r}; expected one of {sorted(OPTIMIZERS)}")
    return cls(x0, population=population, sigma=sigma, lr=lr, **options)
