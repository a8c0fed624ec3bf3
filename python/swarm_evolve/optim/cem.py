"""Cross-Entropy Method with a diagonal Gaussian (Rubinstein 1999; noisy CEM of Szita & Lőrincz 2006).

    θ_i ~ N(μ, diag σ²),  elites = the round(ρN) members with the highest fitness (at least 1)
    μ  ← (1 − s) μ  + s · mean(elites)
    σ² ← (1 − s) σ² + s · var(elites) + extra_std_k²        then σ ← max(σ, sigma_floor)

``lr`` is the smoothing factor s in (0, 1]; s = 1 is plain CEM (no smoothing). The additive noise
term extra_std_k (a float or a schedule k -> float, e.g. decaying to 0) keeps σ from collapsing onto
the elites too early (the noisy CEM of Szita & Lőrincz 2006); ``sigma_floor`` is a hard lower bound on every σ.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .base import GaussianState, Optimizer, check_bool, check_number, check_population, check_x0, reject_unknown
from .population import Population
from .schedules import Schedule

# Default additive noise: a tenth of the paper's policy-weight σ of 0.02 (Sec. IV-A), small next to it, large next to 0.
DEFAULT_EXTRA_STD = 2e-3


class CEM(Optimizer):
    """Diagonal-Gaussian CEM; fitness is maximized and ties among elites are broken by member index."""

    name = "cem"
    # Initial σ, the smoothing s and the elite fraction: the N 300 grid (issue #31, docs/tuning.md) chose
    # 10 % elites and no smoothing (s = 1) over three run seeds.
    DEFAULTS = {"sigma": 0.02, "lr": 1.0, "elite_frac": 0.1}

    def __init__(
        self,
        x0: np.ndarray,
        *,
        population: int,
        sigma: float | np.ndarray,
        lr: float | Callable[[int], float] = 1.0,
        elite_frac: float = DEFAULTS["elite_frac"],
        extra_std: float | Callable[[int], float] = DEFAULT_EXTRA_STD,
        sigma_floor: float = 0.0,
        mirrored: bool = False,
        **unknown: object,
    ) -> None:
        reject_unknown(type(self), unknown)
        mean = check_x0(x0)
        self.mirrored = check_bool("mirrored", mirrored)
        self.population = check_population(population, self.mirrored)
        self.lr_schedule = Schedule("lr", lr, maximum=1.0)
        self.elite_frac = check_number("elite_frac", elite_frac, low=0.0, low_inclusive=False, high=1.0)
        self.extra_std_schedule = Schedule("extra_std", extra_std, minimum_inclusive=True)
        self.sigma_floor = check_number("sigma_floor", sigma_floor, low=0.0, low_inclusive=True)
        self.n_elite = max(1, int(round(self.elite_frac * self.population)))
        self.state = GaussianState.start(mean, sigma, self.sigma_floor)

    def population_size(self) -> int:
        return self.population

    def _sampling_sigma(self) -> np.ndarray:
        return self.state.sigma

    def _update(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        k = self.iteration
        st = self.state
        # Stable sort on −f: equal fitness keeps index order, so the elite set is deterministic.
        elite = np.argsort(-fitness, kind="stable")[: self.n_elite]
        # Only the elites are rebuilt: the whole (N, P) population is 170 MB at the paper's size.
        members = np.stack([population.member(i) for i in elite])
        s = self.lr_schedule(k)
        extra = self.extra_std_schedule(k)
        st.mean = (1.0 - s) * st.mean + s * members.mean(axis=0)
        var = (1.0 - s) * st.sigma**2 + s * members.var(axis=0) + extra**2
        st.sigma = np.maximum(np.sqrt(var), self.sigma_floor)
        return {"lr": s, "extra_std": extra, "elite_fitness_mean": float(fitness[elite].mean())}
