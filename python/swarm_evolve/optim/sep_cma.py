"""sep-CMA-ES baseline (Ros & Hansen 2008, diagonal covariance) through pycma, an optional dependency.

Only registered when pycma (``cma``) is installed. pycma samples its own members, so ``ask`` returns an
``ExplicitPopulation`` (members shipped, not seeds). Its standard-normal draws come from a generator
built from the SeedSequence passed to ``ask``, so ``ask`` stays a function of (state, seed sequence).
Resume is NOT supported: pycma's internal state is a graph of Python objects, not arrays, so
``state_dict`` raises NotImplementedError rather than writing a checkpoint that could not round-trip.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import numpy as np

from .base import (
    STALE_POPULATION,
    Optimizer,
    check_number,
    check_population,
    check_x0,
    fitness_stats,
    reject_unknown,
)
from .population import ExplicitPopulation, Population
from .shaping import check_fitness


def _import_cma():
    # Imported on first use: pycma is optional, and without matplotlib its import warns about plotting,
    # which is irrelevant here and would become an error under strict warning filters.
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*matplotlib.*", category=UserWarning)
        import cma
    return cma


class _SeededRandn:
    """pycma's ``randn(rows, cols)`` hook, drawing from whichever generator ``ask`` installed last."""

    def __init__(self) -> None:
        self.rng = np.random.default_rng(np.random.SeedSequence(0))

    def __call__(self, *shape: int) -> np.ndarray:
        return self.rng.standard_normal(shape)


class SepCMA(Optimizer):
    """sep-CMA-ES via pycma. ``lr`` is pycma's mean learning rate CMA_cmean (1 = standard CMA-ES)."""

    name = "sep_cma"
    DEFAULTS = {"sigma": 0.02, "lr": 1.0}  # pycma's own mean rate: standard CMA-ES

    def __init__(
        self,
        x0: np.ndarray,
        *,
        population: int,
        sigma: float,
        lr: float = 1.0,
        **unknown: object,
    ) -> None:
        reject_unknown(type(self), unknown)
        mean = check_x0(x0)
        self.population = check_population(population, mirrored=False)
        sigma = check_number("sigma", sigma, low=0.0, low_inclusive=False)
        lr = check_number("lr", lr, low=0.0, low_inclusive=False)
        self._randn = _SeededRandn()
        options = {
            "CMA_diagonal": True,
            "popsize": self.population,
            "CMA_cmean": lr,
            "randn": self._randn,
            "verbose": -9,
        }
        self._es = _import_cma().CMAEvolutionStrategy(mean, sigma, options)
        self._iteration = 0

    @property
    def mean(self) -> np.ndarray:
        return np.array(self._es.mean, dtype=np.float64)

    @property
    def iteration(self) -> int:
        return self._iteration

    @property
    def dim(self) -> int:
        return int(self._es.N)

    def population_size(self) -> int:
        return self.population

    def _sampling_sigma(self) -> np.ndarray:
        return np.asarray(self._es.stds, dtype=np.float64)

    def ask(self, seed_sequence: np.random.SeedSequence) -> ExplicitPopulation:
        if not isinstance(seed_sequence, np.random.SeedSequence):
            raise TypeError(f"ask expects a numpy.random.SeedSequence, got {type(seed_sequence).__name__}")
        self._randn.rng = np.random.default_rng(seed_sequence)
        members = np.asarray(self._es.ask(), dtype=np.float64)
        n = members.shape[0]
        return ExplicitPopulation(
            self.mean, self._sampling_sigma(), np.zeros(n, dtype=np.uint64), np.ones(n), explicit_members=members
        )

    def tell(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        if not isinstance(population, ExplicitPopulation):
            raise TypeError(
                f"SepCMA.tell expects the ExplicitPopulation returned by ask, got {type(population).__name__}"
            )
        if not np.array_equal(population.center, self.mean):
            raise ValueError(STALE_POPULATION)
        f = check_fitness(fitness)
        if f.size != len(population):
            raise ValueError(f"fitness has {f.size} entries but the population has {len(population)} members")
        before = self.mean
        # pycma minimizes; this package maximizes.
        self._es.tell(list(population.explicit_members), list(-f))
        self._iteration += 1
        sigma = self._sampling_sigma()
        return {
            "iteration": float(self._iteration - 1),
            "population": float(f.size),
            "update_norm": float(np.linalg.norm(self.mean - before)),
            "param_norm": float(np.linalg.norm(self.mean)),
            "sigma_mean": float(np.mean(sigma)),
            "sigma_min": float(np.min(sigma)),
            "sigma_max": float(np.max(sigma)),
            **fitness_stats(f),
        }

    def state_dict(self) -> dict[str, np.ndarray]:
        raise NotImplementedError("sep_cma (pycma) state is not a set of arrays; checkpoint/resume is unsupported")

    def load_state_dict(self, d: Mapping[str, np.ndarray]) -> None:
        raise NotImplementedError("sep_cma (pycma) state is not a set of arrays; checkpoint/resume is unsupported")
