"""The ask/tell contract shared by every optimizer, plus argument and state checks.

    pop = opt.ask(seed_sequence)       # a pure function of (opt.state, seed_sequence)
    metrics = opt.tell(pop, fitness)   # fitness (N,) is MAXIMIZED; advances opt.state by one iteration

All mutable state lives in ``opt.state``, a dataclass of numpy arrays (scalars as 0-d arrays), so a
checkpoint is ``np.savez(path, **opt.state_dict())`` and resuming is
``opt.load_state_dict(np.load(path, allow_pickle=False))``, bit for bit.
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Mapping
from numbers import Integral

import numpy as np

from .population import Population
from .shaping import check_fitness


def check_x0(x0: object) -> np.ndarray:
    """The initial parameter vector as a fresh float64 1-D array, or ValueError."""
    arr = np.asarray(x0)
    if arr.dtype.kind not in "fiu":
        raise ValueError(f"x0 must be a real numeric array (float or int dtype), got dtype {arr.dtype}")
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"x0 must be a non-empty 1-D array, got shape {arr.shape}")
    arr = arr.astype(np.float64, copy=True)
    if not np.all(np.isfinite(arr)):
        raise ValueError("x0 must be finite; it contains NaN or inf")
    return arr


def check_population(population: object, mirrored: bool) -> int:
    if isinstance(population, bool) or not isinstance(population, Integral):
        raise ValueError(f"population must be an integer >= 2, got {population!r}")
    n = int(population)
    if n < 2:
        raise ValueError(f"population must be an integer >= 2, got {n}")
    if mirrored and n % 2:
        raise ValueError(f"population must be even with mirrored sampling (pairs ε, −ε), got {n}")
    return n


def check_sigma_array(sigma: object, dim: int) -> np.ndarray:
    """A positive finite scalar or per-parameter (dim,) array, returned as a (dim,) float64 array."""
    if callable(sigma) or isinstance(sigma, bool):
        raise ValueError(
            f"sigma must be a number > 0 or an array of shape ({dim},) with entries > 0, got {sigma!r}"
        )
    arr = np.asarray(sigma)
    if arr.dtype.kind not in "fiu" or arr.shape not in ((), (dim,)):
        raise ValueError(
            f"sigma must be a number > 0 or an array of shape ({dim},) with entries > 0, "
            f"got dtype {arr.dtype} shape {arr.shape}"
        )
    arr = np.broadcast_to(arr.astype(np.float64), (dim,)).copy()
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError("sigma must be finite and > 0 everywhere")
    return arr


def check_number(name: str, value: object, *, low: float, low_inclusive: bool, high: float | None = None) -> float:
    bound = f">= {low}" if low_inclusive else f"> {low}"
    expected = f"a finite number {bound}" + (f" and <= {high}" if high is not None else "")
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be {expected}, got {value!r}")
    v = float(value)
    ok = np.isfinite(v) and (v >= low if low_inclusive else v > low) and (high is None or v <= high)
    if not ok:
        raise ValueError(f"{name} must be {expected}, got {v!r}")
    return v


def check_count(name: str, value: object) -> int:
    """A whole number of at least 1 (agents, neighbours, candidates); a bool is refused, not read as 0 or 1."""
    if isinstance(value, bool) or not isinstance(value, Integral) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return int(value)


def check_bool(name: str, value: object) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def option_names(cls: type) -> list[str]:
    """Keyword-only constructor options of an optimizer class (population, sigma, lr and the rest)."""
    params = inspect.signature(cls.__init__).parameters.values()
    return [p.name for p in params if p.kind is inspect.Parameter.KEYWORD_ONLY]


def reject_unknown(cls: type, unknown: Mapping[str, object]) -> None:
    # Constructors take **unknown only to turn a misspelt option into a ValueError that lists the valid ones.
    if unknown:
        import difflib

        close = {key: difflib.get_close_matches(key, option_names(cls), n=1) for key in sorted(unknown)}
        hint = "".join(f" (did you mean '{match[0]}' for '{key}'?)" for key, match in close.items() if match)
        raise ValueError(
            f"unknown option(s) {sorted(unknown)} for {cls.__name__}{hint}; expected some of {option_names(cls)}"
        )


def seeds_and_signs(
    seed_sequence: np.random.SeedSequence, n: int, mirrored: bool
) -> tuple[np.ndarray, np.ndarray]:
    """Per-member noise seeds drawn from seed_sequence; mirrored pairs (2j, 2j+1) share a seed, signs +1/−1.

    ``generate_state`` does not advance the SeedSequence, so the same sequence always gives the same seeds.
    """
    if not isinstance(seed_sequence, np.random.SeedSequence):
        raise TypeError(f"ask expects a numpy.random.SeedSequence, got {type(seed_sequence).__name__}")
    if mirrored:
        seeds = np.repeat(seed_sequence.generate_state(n // 2, dtype=np.uint64), 2)
        signs = np.tile(np.array([1.0, -1.0]), n // 2)
    else:
        seeds = seed_sequence.generate_state(n, dtype=np.uint64)
        signs = np.ones(n)
    return seeds, signs


STALE_POPULATION = (
    "population does not match the optimizer's current state; pass the population from the latest ask"
)


def fitness_stats(f: np.ndarray) -> dict[str, float]:
    return {
        "fitness_mean": float(np.mean(f)),
        "fitness_std": float(np.std(f)),
        "fitness_min": float(np.min(f)),
        "fitness_max": float(np.max(f)),
    }


def checked_fitness(population, fitness, mean: np.ndarray, sampling_sigma: np.ndarray) -> np.ndarray:
    """The fitness a tell receives, as float64, or the error: not a Population, a stale one (asked before
    the last tell, which would silently apply a wrong update), or fitness that does not fit it."""
    if not isinstance(population, Population):
        raise TypeError(f"tell expects the Population returned by ask, got {type(population).__name__}")
    if not (np.array_equal(population.center, mean) and np.array_equal(population.sigma, sampling_sigma)):
        raise ValueError(STALE_POPULATION)
    return fitness_of(population, fitness)


def fitness_of(population, fitness) -> np.ndarray:
    """`fitness` as float64, one finite score per member of `population`, or the error that says why not."""
    try:
        f = check_fitness(fitness)
    except ValueError as err:
        raise ValueError(f"tell: {err}") from None
    if f.size != len(population):
        raise ValueError(f"fitness has {f.size} entries but the population has {len(population)} members")
    return f


@dataclasses.dataclass
class GaussianState:
    """The state of a diagonal-Gaussian search that keeps nothing but its distribution (CEM and GASS)."""

    mean: np.ndarray  # μ, (P,)
    sigma: np.ndarray  # per-parameter σ, (P,)
    iteration: np.ndarray  # 0-d int64

    @classmethod
    def start(cls, mean: np.ndarray, sigma: float | np.ndarray, sigma_floor: float) -> GaussianState:
        """Iteration 0 at `mean` (a checked x0), with σ checked and raised to `sigma_floor`."""
        return cls(mean=mean, sigma=np.maximum(check_sigma_array(sigma, mean.size), sigma_floor),
                   iteration=np.asarray(0, dtype=np.int64))


class Optimizer:
    """Base of ES, CEM and GASS. Subclasses set ``self.state`` (a dataclass with ``mean``, ``sigma``
    and an int64 0-d ``iteration``), and implement ``population_size``, ``_sampling_sigma`` and ``_update``."""

    name = "base"
    mirrored = False
    state: object
    # What `swarm-evolve` passes for sigma and lr when they are not given: each algorithm's own, since lr
    # means a different thing in each; and any option a tuning grid chose (docs/tuning.md has the grids).
    # TrainConfig records them all in config.json, so a run keeps them when a later grid moves one.
    DEFAULTS: dict[str, float] = {}

    @property
    def mean(self) -> np.ndarray:
        """The current center: what a test evaluation runs with σ = 0. A copy, so callers cannot alter state."""
        return self.state.mean.copy()

    @property
    def iteration(self) -> int:
        return int(self.state.iteration)

    @property
    def dim(self) -> int:
        return int(self.state.mean.size)

    def population_size(self) -> int:
        raise NotImplementedError

    def _sampling_sigma(self) -> np.ndarray:
        raise NotImplementedError

    def _update(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        raise NotImplementedError

    def ask(self, seed_sequence: np.random.SeedSequence) -> Population:
        seeds, signs = seeds_and_signs(seed_sequence, self.population_size(), self.mirrored)
        return Population(self.state.mean.copy(), self._sampling_sigma().copy(), seeds, signs)

    def _check_told(self, population: Population, fitness: np.ndarray) -> np.ndarray:
        f = checked_fitness(population, fitness, self.state.mean, self._sampling_sigma())
        if f.size != self.population_size():
            raise ValueError(
                f"population has {f.size} members, expected {self.population_size()} at iteration {self.iteration}"
            )
        return f

    def tell(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        """Updates the search distribution from one generation and advances the iteration by one.

        `population` is the Population the latest `ask` returned (an older one is refused, since its update
        would be silently wrong); `fitness` holds one finite value per member, in member order, and is
        MAXIMIZED: higher is better (negate a loss). Returns the iteration's metrics: the step's and the
        mean's norms (`update_norm`, `param_norm`), the σ it sampled with (`sigma_mean`, `sigma_min`,
        `sigma_max`), fitness statistics and the algorithm's own."""
        f = self._check_told(population, fitness)
        before = self.state.mean.copy()
        metrics = {"iteration": float(self.iteration), "population": float(f.size)}
        metrics.update(self._update(population, f))
        self.state.iteration = np.asarray(self.state.iteration + 1, dtype=np.int64)
        sigma = self._sampling_sigma()
        metrics.update(
            update_norm=float(np.linalg.norm(self.state.mean - before)),
            param_norm=float(np.linalg.norm(self.state.mean)),
            sigma_mean=float(np.mean(sigma)),
            sigma_min=float(np.min(sigma)),
            sigma_max=float(np.max(sigma)),
            **fitness_stats(f),
        )
        return metrics

    def state_dict(self) -> dict[str, np.ndarray]:
        """Copies of every state array, keyed by field name; ready for ``np.savez(path, **d)``."""
        return {f.name: np.array(getattr(self.state, f.name), copy=True) for f in dataclasses.fields(self.state)}

    def load_state_dict(self, d: Mapping[str, np.ndarray]) -> None:
        """Replace the state with d (e.g. ``np.load(path, allow_pickle=False)``); shapes and dtypes must match."""
        current = self.state_dict()
        if set(d.keys()) != set(current):
            raise ValueError(f"state keys {sorted(d.keys())} do not match {type(self).__name__}'s {sorted(current)}")
        loaded = {}
        for key, ref in current.items():
            value = np.array(d[key], copy=True)
            if value.shape != ref.shape or value.dtype != ref.dtype:
                raise ValueError(
                    f"state[{key!r}] has shape {value.shape} dtype {value.dtype}, expected {ref.shape} {ref.dtype}"
                )
            if value.dtype.kind == "f" and not np.all(np.isfinite(value)):
                raise ValueError(f"state[{key!r}] contains NaN or inf")
            loaded[key] = value
        self.state = dataclasses.replace(self.state, **loaded)
