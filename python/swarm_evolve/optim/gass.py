"""Gradient-Based Adaptive Stochastic Search with independent Gaussians (Fan et al. 2018, Alg. 1).

Per parameter: T(θ) = (θ, θ²), natural parameters ω = (μ/σ², −1/(2σ²)), weights w_i = S(J_i) > 0,
η = Σ w_i, and

    ω ← ω + α_k V⁻¹ (1/η) Σ_i w_i (T(θ_i) − (μ, σ² + μ²)),     V = V̂ (paper eq. 8) + γI.

How it is computed. The update is equivariant under any affine change of coordinates of θ: with
θ = μ + σ ε, T(ε) is a linear transform A T(θ) + b, V̂ and the weighted mean transform with the same A,
and ω = Aᵀ ω_ε, so the step taken in ε-coordinates maps exactly onto the step above (γ aside). We
therefore compute in the standardized coordinates ε = (θ − μ)/σ, the members' own noise: there the
current model is N(0, 1), ω_ε = (0, −1/2), and the exact Fisher matrix is diag(1, 2). This avoids the
catastrophic conditioning of V in raw units (its determinant is 2σ⁶), and makes γ dimensionless: γ
regularizes V relative to the model's own scale, so one default suits weights of any magnitude
(γ = 0 is the paper's V̂ exactly; it needs N ≥ 3 and raises FloatingPointError if V̂ is singular).
Then σ_ε² = −1/(2ω_ε,2), μ_ε = ω_ε,1 σ_ε², and μ ← μ + σ μ_ε, σ ← σ · σ_ε.

Streamed. V̂ and the weighted mean need only per-parameter sums of ε, ε², ε³, ε⁴ and of w̄ε, w̄ε²
(``TMoments``), so they are accumulated one noise seed at a time, as ES accumulates its gradient, never
building the (N, P) noise matrix (170 MB at the paper's N 300, P 71,003).

Keeping ω₂ < 0. If a step would make ω_ε,2 ≥ −1/(2R), with R = ``max_var_ratio``, it is clipped to
−1/(2R): each iteration may multiply a variance by at most R (σ by √R), and never make it infinite or
negative. Clipped parameters are counted in the ``var_capped`` metric.

Schedules (Theorem 1's conditions): α_k = lr_k / (k+1)^a with a = ``lr_decay`` and
N_k = round(N₀ (k+1)^ξ) with ξ = ``population_growth``, rounded to an even number when mirrored; both
exponents default to 0 (constant), as the paper ran it. ``ask`` returns N_k members at iteration k.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .base import GaussianState, Optimizer, check_bool, check_number, check_population, check_x0, reject_unknown
from .population import Population
from .schedules import Schedule
from .shaping import DEFAULT_GASS_BETA, exp_centered_ranks

DEFAULT_GAMMA = 1e-8  # relative to the standardized Fisher diag(1, 2): a tie-breaker for tiny N, not a prior
DEFAULT_MAX_VAR_RATIO = 4.0  # σ may at most double per iteration


@dataclass
class TMoments:
    """Per-parameter sums over the samples x_i (standardized noise) that one GASS step needs, streamed.

    For paper eq. 8 the unweighted sums of T(x) = (x, x²) and of its products, Σx, Σx², Σx³, Σx⁴, and
    for Alg. 1 line 7 the normalized weighted sums Σ w̄ x and Σ w̄ x², with w̄ = w / η. Six (P,) arrays
    instead of the (N, P) noise matrix, accumulated one seed at a time as ES accumulates its gradient.
    """

    n: int
    s1: np.ndarray
    s2: np.ndarray
    s3: np.ndarray
    s4: np.ndarray
    g1: np.ndarray
    g2: np.ndarray

    @classmethod
    def zeros(cls, dim: int) -> "TMoments":
        return cls(0, *(np.zeros(dim) for _ in range(6)))

    def add(self, eps: np.ndarray, signs: np.ndarray, weights: np.ndarray) -> None:
        """Adds the samples signs[j] · eps (one seed's members) with normalized weights[j].

        Odd powers carry the sign, even powers do not; a mirrored pair's odd terms cancel exactly."""
        signed, count = float(np.sum(signs)), float(signs.size)
        sq = eps * eps
        self.n += signs.size
        if signed:
            self.s1 += signed * eps
            self.s3 += signed * (sq * eps)
        self.s2 += count * sq
        self.s4 += count * (sq * sq)
        self.g1 += float(np.sum(weights * signs)) * eps
        self.g2 += float(np.sum(weights)) * sq

    @classmethod
    def of_samples(cls, x: np.ndarray, weights: np.ndarray) -> "TMoments":
        """The moments of explicit samples x (N, P) with weights (N,), normalized here."""
        m = cls.zeros(x.shape[1])
        w = weights / weights.sum()
        for i in range(x.shape[0]):
            m.add(x[i], np.ones(1), w[i : i + 1])
        return m

    def covariance(self) -> np.ndarray:
        """Per-parameter 2×2 sample covariance of T: paper eq. 8, (P, 2, 2).

        V̂ = 1/(N−1) Σ T Tᵀ − 1/(N²−N) (Σ T)(Σ T)ᵀ, as the paper writes it; on standardized samples both
        terms are O(1), so the subtraction loses nothing."""
        n = self.n
        c = 1.0 / (n - 1)
        d = 1.0 / (n * n - n)
        v = np.empty((self.s1.size, 2, 2))
        v[:, 0, 0] = c * self.s2 - d * self.s1 * self.s1
        v[:, 0, 1] = v[:, 1, 0] = c * self.s3 - d * self.s1 * self.s2
        v[:, 1, 1] = c * self.s4 - d * self.s2 * self.s2
        return v


def population_moments(population: Population, weights: np.ndarray) -> TMoments:
    """TMoments of a population's signed noise s_i ε_i, one distinct seed at a time."""
    m = TMoments.zeros(population.dim)
    w = weights / weights.sum()
    for members, eps in population.seed_groups():
        m.add(eps, population.signs[members], w[members])
    return m


def solve_2x2(v: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Solve v[j] x[j] = r[j] for every j at once by Cramer's rule; v (P, 2, 2), r (P, 2)."""
    a, b, c, d = v[:, 0, 0], v[:, 0, 1], v[:, 1, 0], v[:, 1, 1]
    det = a * d - b * c
    if np.any(det == 0) or not np.all(np.isfinite(det)):
        raise FloatingPointError("singular 2x2 variance matrix in GASS; use gamma > 0 or a larger population")
    return np.stack(((d * r[:, 0] - b * r[:, 1]) / det, (a * r[:, 1] - c * r[:, 0]) / det), axis=1)


def gass_step(
    moments: TMoments,
    lr: float,
    gamma: float,
    max_var_ratio: float,
    v: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, int]:
    """One GASS step in standardized coordinates from the moments of the members' noise ε and weights.

    Returns (μ_ε, σ_ε², number of capped parameters): the new model in ε-coordinates, to be mapped back
    as μ + σ μ_ε and σ² σ_ε². ``v`` replaces the sample V̂ (e.g. with the exact Fisher diag(1, 2)).
    """
    v = moments.covariance() if v is None else np.array(v, dtype=np.float64)
    v[:, 0, 0] += gamma
    v[:, 1, 1] += gamma
    # Alg. 1 line 7: (1/η) Σ w_i (T(ε_i) − E[T]) with E[T] = (0, 1) under the current model N(0, 1).
    grad = np.stack((moments.g1, moments.g2 - 1.0), axis=1)
    delta = lr * solve_2x2(v, grad)
    omega1 = delta[:, 0]
    omega2 = -0.5 + delta[:, 1]
    limit = -0.5 / max_var_ratio
    capped = omega2 > limit
    omega2 = np.where(capped, limit, omega2)
    var = -0.5 / omega2
    return omega1 * var, var, int(capped.sum())


class GASS(Optimizer):
    """Diagonal-Gaussian GASS. ``shaping`` (fitness -> positive weights) defaults to exp_centered_ranks(f, beta)."""

    name = "gass"
    # Initial σ, the natural-gradient step α in ε-coordinates (α 1 is a full step to the weighted moments)
    # and the shaping's β: the N 300 grid's winner (docs/tuning.md).
    DEFAULTS = {"sigma": 0.02, "lr": 1.0, "beta": DEFAULT_GASS_BETA}

    def __init__(
        self,
        x0: np.ndarray,
        *,
        population: int,
        sigma: float | np.ndarray,
        lr: float | Callable[[int], float],
        lr_decay: float = 0.0,
        population_growth: float = 0.0,
        gamma: float = DEFAULT_GAMMA,
        beta: float | None = None,
        shaping: Callable[[np.ndarray], np.ndarray] | None = None,
        max_var_ratio: float = DEFAULT_MAX_VAR_RATIO,
        sigma_floor: float = 0.0,
        mirrored: bool = False,
        **unknown: object,
    ) -> None:
        reject_unknown(type(self), unknown)
        mean = check_x0(x0)
        self.mirrored = check_bool("mirrored", mirrored)
        self.population = check_population(population, self.mirrored)
        self.lr_schedule = Schedule("lr", lr)
        self.lr_decay = check_number("lr_decay", lr_decay, low=0.0, low_inclusive=True)
        self.population_growth = check_number("population_growth", population_growth, low=0.0, low_inclusive=True)
        self.gamma = check_number("gamma", gamma, low=0.0, low_inclusive=True)
        self.max_var_ratio = check_number("max_var_ratio", max_var_ratio, low=1.0, low_inclusive=False)
        self.sigma_floor = check_number("sigma_floor", sigma_floor, low=0.0, low_inclusive=True)
        if shaping is not None and beta is not None:
            raise ValueError("give either shaping (a callable) or beta (for exp_centered_ranks), not both")
        if shaping is not None and not callable(shaping):
            raise ValueError(f"shaping must be a callable fitness -> positive weights, got {shaping!r}")
        self.beta = DEFAULT_GASS_BETA if beta is None else check_number("beta", beta, low=0.0, low_inclusive=False)
        self.shaping = shaping
        self.state = GaussianState.start(mean, sigma, self.sigma_floor)

    def population_size(self) -> int:
        n = self.population * (self.iteration + 1) ** self.population_growth
        if self.mirrored:
            return max(2, 2 * int(round(n / 2)))
        return max(2, int(round(n)))

    def _sampling_sigma(self) -> np.ndarray:
        return self.state.sigma

    def _weights(self, fitness: np.ndarray) -> np.ndarray:
        if self.shaping is None:
            return exp_centered_ranks(fitness, self.beta)
        w = np.asarray(self.shaping(fitness), dtype=np.float64)
        if w.shape != fitness.shape or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"shaping must return {fitness.size} finite weights > 0")
        return w

    def _update(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        k = self.iteration
        st = self.state
        w = self._weights(fitness)
        lr = self.lr_schedule(k) / (k + 1) ** self.lr_decay
        mu_e, var_e, capped = gass_step(population_moments(population, w), lr, self.gamma, self.max_var_ratio)
        st.mean = st.mean + st.sigma * mu_e
        st.sigma = np.maximum(st.sigma * np.sqrt(var_e), self.sigma_floor)
        return {"lr": lr, "var_capped": float(capped), "eta": float(w.sum())}
