"""Blockwise optimization: one member vector, each block (a slice) searched by its own optimizer.

    opt = Blockwise([("attack", ES(w0, ...)), ("gains", GASS(g0, ...))])
    pop = opt.ask(seed_sequence)       # one population over the whole vector
    metrics = opt.tell(pop, fitness)   # every block's tell, on its own slice of the same members

The blocks share the members: member i is θ_i = μ + σ ⊙ (s_i ε_i) over the whole vector, with μ and σ the
blocks' centres and sampling σs laid end to end, so an evaluator rebuilds it from (centre, σ, seed, sign)
exactly as for a single optimizer. Block b's view of member i is its slice, and its noise is the slice of
ε_i (numpy's normal stream is sequential, so a slice is the first `stop` draws, cut). Each block then
updates from the same fitness by its own rule: ES + Adam on network weights, GASS's second-order step on
a few plugin gains (Fan et al. 2018's closing suggestion). The blocks must therefore agree on the
population size and on mirroring; a block's σ is in the vector's units, which for gains is their scale.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .base import Optimizer, checked_fitness, fitness_stats, seeds_and_signs
from .population import Population


def noise_slice(seed: int, start: int, stop: int) -> np.ndarray:
    """ε(seed)[start:stop] of a member's standard-normal noise, without drawing past `stop`."""
    return np.random.default_rng(np.random.SeedSequence(int(seed))).standard_normal(stop)[start:]


@dataclass(eq=False)
class BlockPopulation(Population):
    """One block's view of a population: its slice [start, stop) of every member and of their noise."""

    start: int = 0

    @property
    def stop(self) -> int:
        return self.start + self.dim

    def noise_matrix(self) -> np.ndarray:
        if self._noise is None:
            unique, inverse = np.unique(self.noise_seeds, return_inverse=True)
            rows = np.stack([noise_slice(s, self.start, self.stop) for s in unique])
            self._noise = self.signs[:, None] * rows[inverse]
        return self._noise

    def weighted_noise_sum(self, weights: np.ndarray) -> np.ndarray:
        weights = np.asarray(weights, dtype=np.float64)
        if weights.shape != self.noise_seeds.shape:
            raise ValueError(f"weights must have shape {self.noise_seeds.shape}, got {weights.shape}")
        if self._noise is not None:
            return weights @ self._noise
        unique, inverse = np.unique(self.noise_seeds, return_inverse=True)
        per_seed = np.bincount(inverse, weights=weights * self.signs, minlength=unique.size)
        total = np.zeros(self.dim)
        for seed, w in zip(unique, per_seed):  # ascending seeds, as Population sums them
            if w != 0.0:
                total += w * noise_slice(seed, self.start, self.stop)
        return total

    def noise(self, i: int) -> np.ndarray:
        if self._noise is not None:
            return self._noise[i].copy()
        return np.float64(self.signs[i]) * noise_slice(self.noise_seeds[i], self.start, self.stop)

    def member(self, i: int) -> np.ndarray:
        # The operation order of make_member, so a block's member is the evaluated member's slice, bit for bit.
        return self.center + self.sigma * self.noise(i)

    def members(self) -> np.ndarray:
        return self.center[None, :] + self.sigma * self.noise_matrix()


class Blockwise(Optimizer):
    """Per-block optimizers over one vector, in the order given (a layout's block order)."""

    name = "blockwise"

    def __init__(self, parts: Sequence[tuple[str, Optimizer]]) -> None:
        if not parts:
            raise ValueError("Blockwise needs at least one block")
        names = [name for name, _ in parts]
        if len(set(names)) != len(names):
            raise ValueError(f"block names repeat: {', '.join(names)}")
        for name, opt in parts:
            if type(opt).ask is not Optimizer.ask:  # e.g. sep-CMA samples its own members
                raise ValueError(f"block '{name}': {opt.name} samples its own members, so it cannot share a "
                                 f"population; use es, cem or gass")
        first_name, first = parts[0]
        for name, opt in parts[1:]:
            if opt.mirrored != first.mirrored:
                raise ValueError(f"blocks '{first_name}' and '{name}' differ in mirrored sampling "
                                 f"({first.mirrored} and {opt.mirrored}); the blocks share their members")
        self.parts = tuple(parts)
        self.mirrored = first.mirrored
        self._check_sizes()
        starts = np.cumsum([0] + [opt.dim for _, opt in parts])
        self.slices = {name: slice(int(a), int(b)) for (name, _), a, b in zip(parts, starts[:-1], starts[1:])}

    def _check_sizes(self) -> None:
        sizes = {name: opt.population_size() for name, opt in self.parts}
        if len(set(sizes.values())) > 1:
            raise ValueError("the blocks ask for different population sizes ("
                             + ", ".join(f"{n} {s}" for n, s in sizes.items()) + "); they share their members")

    # -- the Optimizer surface, over the concatenated blocks ---------------------------------------------
    @property
    def mean(self) -> np.ndarray:
        return np.concatenate([opt.mean for _, opt in self.parts])

    @property
    def iteration(self) -> int:
        return self.parts[0][1].iteration

    @property
    def dim(self) -> int:
        return sum(opt.dim for _, opt in self.parts)

    def population_size(self) -> int:
        self._check_sizes()
        return self.parts[0][1].population_size()

    def _sampling_sigma(self) -> np.ndarray:
        return np.concatenate([np.broadcast_to(opt._sampling_sigma(), (opt.dim,)) for _, opt in self.parts])

    def ask(self, seed_sequence: np.random.SeedSequence) -> Population:
        seeds, signs = seeds_and_signs(seed_sequence, self.population_size(), self.mirrored)
        return Population(self.mean, self._sampling_sigma(), seeds, signs)

    def tell(self, population: Population, fitness: np.ndarray) -> dict[str, float]:
        if isinstance(population, Population) and not population.seeded:
            raise TypeError("tell expects the seeded Population returned by ask, got explicit members")
        f = checked_fitness(population, fitness, self.mean, self._sampling_sigma())
        before = self.mean
        metrics = {"iteration": float(self.iteration), "population": float(f.size)}
        for name, opt in self.parts:
            view = BlockPopulation(opt.state.mean.copy(), opt._sampling_sigma().copy(), population.noise_seeds,
                                   population.signs, start=self.slices[name].start)
            if population._noise is not None:  # the caller built the noise already: slice it, not regenerate
                view._noise = population._noise[:, self.slices[name]]
            for key, value in opt.tell(view, f).items():
                if key not in ("iteration", "population") and not key.startswith("fitness_"):
                    metrics[f"{name}/{key}"] = value
        sigma = self._sampling_sigma()
        metrics.update(update_norm=float(np.linalg.norm(self.mean - before)),
                       param_norm=float(np.linalg.norm(self.mean)), sigma_mean=float(np.mean(sigma)),
                       sigma_min=float(np.min(sigma)), sigma_max=float(np.max(sigma)), **fitness_stats(f))
        return metrics

    def state_dict(self) -> dict[str, np.ndarray]:
        """Every block's state, keyed '<block>/<field>'."""
        return {f"{name}/{key}": value for name, opt in self.parts for key, value in opt.state_dict().items()}

    def load_state_dict(self, d: Mapping[str, np.ndarray]) -> None:
        expected = set(self.state_dict())
        if set(d.keys()) != expected:
            raise ValueError(f"state keys {sorted(d.keys())} do not match the blocks' {sorted(expected)}")
        iterations = {int(d[f"{name}/iteration"]) for name, _ in self.parts}
        if len(iterations) > 1:
            raise ValueError("the blocks' states are at different iterations")
        previous = [opt.state_dict() for _, opt in self.parts]
        for name, opt in self.parts:
            prefix = f"{name}/"
            try:
                opt.load_state_dict({k[len(prefix):]: v for k, v in d.items() if k.startswith(prefix)})
            except ValueError as error:  # all blocks or none: put back the ones already loaded
                for (_, done), state in zip(self.parts, previous):
                    done.load_state_dict(state)
                raise ValueError(f"block '{name}': {error}") from None
