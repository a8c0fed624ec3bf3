"""Evolution Strategies (Fan et al. 2018, Alg. 2; Salimans et al. 2017, OpenAI-ES).

    g = (1 / (N σ)) Σ_i S(J_i) s_i ε_i          S = centered ranks, s_i ε_i the member's signed noise
    g ← g − wd · θ                              optional L2 weight decay
    θ ← θ + Adam(g)                             ascent (Kingma & Ba 2014, with bias correction)

With mirrored pairs (ε, −ε) the sum equals Σ_pairs (S(J+) − S(J−)) ε. σ is one scalar for all
parameters; σ and the learning rate may each be a schedule k -> float.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .base import Optimizer, check_bool, check_number, check_population, check_x0, reject_unknown
from .population import Population
from .schedules import Schedule
from .shaping import centered_ranks

# Adam constants as in Kingma & Ba 2014 (Alg. 1), which the paper's Alg. 2 uses.
ADAM_BETA1 = 0.9
ADAM_BETA2 = 0.999
ADAM_EPS = 1e-8


@dataclass
class ESState:
    mean: np.ndarray  # θ, (P,)
    adam_m: np.ndarray  # Adam first moment, (P,)
    adam_v: np.ndarray  # Adam second moment, (P,)
    sigma: np.ndarray  # 0-d: σ_k for the current iteration (derived from the schedule, kept for checkpoints)
    iteration: np.ndarray  # 0-d int64: k, the number of completed tells


def adam_step(
    grad: np.ndarray, m: np.ndarray, v: np.ndarray, t: int, lr: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One Adam step for gradient ASCENT at step number t >= 1: returns (step, new m, new v)."""
    m = ADAM_BETA1 * m + (1.0 - ADAM_BETA1) * grad
    v = ADAM_BETA2 * v + (1.0 - ADAM_BETA2) * grad * grad
    m_hat = m / (1.0 - ADAM_BETA1**t)
    v_hat = v / (1.0 - ADAM_BETA2**t)
    return lr * m_hat / (np.sqrt(v_hat) + ADAM_EPS), m, v


class ES(Optimizer):
    """OpenAI-style ES with centered-rank shaping and Adam (or plain SGD with ``optimizer="sgd"``)."""

    name = "es"
    # docs/tuning.md: the N 300 grid on base_attack_small (issue #31), σ 0.01 and Adam step 0.003 over three
    # run seeds; the paper flew σ 0.02 (Sec. IV-A).
    DEFAULTS = {"sigma": 0.01, "lr": 0.003}

    def __init__(
        self,
        x0: np.ndarray,
        *,
        population: int,
        sigma: float | Callable[[int], float],
        lr: float | Callable[[int], float],
        mirrored: bool = True,
        weight_decay: float = 0.0,
        optimizer: str = "adam",
        **unknown: object,
    ) -> None:
        reject_unknown(type(self), unknown)
        mean = check_x0(x0)
        self.mirrored = check_bool("mirrored", mirrored)
        self.population = check_population(population, self.mirrored)
        self.sigma_schedule = Schedule("sigma", sigma)
        self.lr_schedule = Schedule("lr", lr)
        self.weight_decay = check_number("weight_decay", weight_decay, low=0.0, low_inclusive=True)
        if optimizer not in ("adam", "sgd"):
            raise ValueError(f"optimizer must be 'adam' or 'sgd', got {optimizer!r}")
        self.optimizer = optimizer
        self.state = ESState(
            mean=mean,
            adam_m=np.zeros_like(mean),
            adam_v=np.zeros_like(mean),
            sigma=np.asarray(self.sigma_schedule(0), dtype=np.float64),
            iteration=np.asarray(0, dtype=np.int64),
        )

    def population_size(self) -> int:
        return self.population

    def _sampling_sigma(self) -> np.ndarray:
        return self.state.sigma

    def _update(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        k = self.iteration
        st = self.state
        # Both schedule values first: a schedule that raises must leave the state untouched.
        lr = self.lr_schedule(k)
        next_sigma = self.sigma_schedule(k + 1)
        shaped = centered_ranks(fitness)
        grad = population.weighted_noise_sum(shaped) / (fitness.size * float(st.sigma))
        if self.weight_decay:
            grad = grad - self.weight_decay * st.mean
        if self.optimizer == "adam":
            step, st.adam_m, st.adam_v = adam_step(grad, st.adam_m, st.adam_v, k + 1, lr)
        else:
            step = lr * grad
        st.mean = st.mean + step
        # σ for the next iteration, a pure function of the counter the base is about to advance.
        st.sigma = np.asarray(next_sigma, dtype=np.float64)
        return {"lr": lr, "grad_norm": float(np.linalg.norm(grad))}
