"""The Deep GA (Such et al. 2017, "Deep Neuroevolution", Sec. 3 and Alg. 1) on the ask/tell interface.

A genome is its chain of mutation seeds (τ_1, ..., τ_n): θ = θ_0 + Σ_j σ ε(τ_j), θ_0 the run's x0, so a
generation travels to the workers as seed chains and each worker rebuilds its members (population.py,
``make_chain_member``); rebuilding from θ_0 costs n noise draws, n the genome's age in generations, so
workers start from the genome's longest ancestor they hold (evaluate/chain_cache.py).

Each generation of N members is

    members 0..C−1   the elite candidates: last generation's C best genomes, unchanged, re-evaluated on
                     this generation's fresh episodes (member 0 is the elite)
    members C..N−1   children: a parent drawn uniformly from last generation's T best (truncation
                     selection), plus one Gaussian mutation σ ε(τ), τ a fresh seed

and ``tell`` ranks the N by fitness: the T best become the parents; the elite is the candidate with the best
re-evaluated fitness (elitism with re-evaluation, Such et al. Sec. 3: a genome becomes the elite only on
episodes other than those that selected it), and the next candidates are the elite and the C − 1 best of
the rest. ``mean``, what tests and policy files use, is the elite's decoded weights. ``lr`` is the
truncation fraction T / N. Generation 0 is θ_0 itself and N − 1 mutations of it.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .base import (STALE_POPULATION, Optimizer, check_count, check_number, check_population, check_x0, fitness_of,
                   reject_unknown)
from .population import ChainPopulation, Population, make_chain_member


@dataclass
class GAState:
    mean: np.ndarray      # the elite's decoded weights θ_e, (P,)
    origin: np.ndarray    # θ_0, (P,): every chain starts here
    sigma: np.ndarray     # 0-d: the mutation power σ
    parents: np.ndarray   # (T', L) uint64: the parents' seed chains, each padded with zeros to L
    parent_lengths: np.ndarray  # (T',) int64: each parent's chain length
    candidates: np.ndarray       # (C', L) uint64: the elite candidates' chains (row 0 the elite), padded
    candidate_lengths: np.ndarray  # (C',) int64
    iteration: np.ndarray  # 0-d int64


_CHAIN_KEYS = ("parents", "parent_lengths", "candidates", "candidate_lengths")


def _pack(chains: list[tuple[int, ...]]) -> tuple[np.ndarray, np.ndarray]:
    lengths = np.array([len(c) for c in chains], dtype=np.int64)
    packed = np.zeros((len(chains), int(lengths.max(initial=0))), dtype=np.uint64)
    for row, chain in zip(packed, chains):
        row[: len(chain)] = chain
    return packed, lengths


def _unpack(packed: np.ndarray, lengths: np.ndarray) -> list[tuple[int, ...]]:
    return [tuple(int(s) for s in row[:n]) for row, n in zip(packed, lengths)]


class GA(Optimizer):
    """Truncation-selection GA with Gaussian mutation and re-evaluated elites, genomes as seed chains."""

    name = "ga"
    mirrored = False
    # Untuned: σ the paper's ES perturbation size (Sec. IV-A), T / N as CEM's elite fraction (docs/tuning.md).
    DEFAULTS = {"sigma": 0.02, "lr": 0.2}

    def __init__(
        self,
        x0: np.ndarray,
        *,
        population: int,
        sigma: float,
        lr: float = 0.2,
        candidates: int = 10,
        **unknown: object,
    ) -> None:
        reject_unknown(type(self), unknown)
        origin = check_x0(x0)
        self.population = check_population(population, mirrored=False)
        sigma = check_number("sigma", sigma, low=0.0, low_inclusive=False)
        self.truncation = check_number("lr (the GA's truncation fraction)", lr, low=0.0, low_inclusive=False,
                                       high=1.0)
        candidates = check_count("candidates", candidates)
        self.n_parents = max(1, int(round(self.truncation * self.population)))
        # At most the parents (the candidates are the best genomes) and at least one child per generation.
        self.n_candidates = min(int(candidates), self.n_parents, self.population - 1)
        empty, none = _pack([()])
        self.state = GAState(mean=origin.copy(), origin=origin, sigma=np.asarray(sigma, dtype=np.float64),
                             parents=empty, parent_lengths=none, candidates=empty.copy(),
                             candidate_lengths=none.copy(), iteration=np.asarray(0, dtype=np.int64))

    def population_size(self) -> int:
        return self.population

    def _sampling_sigma(self) -> np.ndarray:
        return self.state.sigma

    def ask(self, seed_sequence: np.random.SeedSequence) -> ChainPopulation:
        if not isinstance(seed_sequence, np.random.SeedSequence):
            raise TypeError(f"ask expects a numpy.random.SeedSequence, got {type(seed_sequence).__name__}")
        st = self.state
        candidates = _unpack(st.candidates, st.candidate_lengths)
        parents = _unpack(st.parents, st.parent_lengths)
        n_children = self.population - len(candidates)
        # One draw gives the mutation seeds and the parent picks; generate_state leaves the sequence as it was.
        words = seed_sequence.generate_state(2 * n_children, dtype=np.uint64)
        mutations, picks = words[:n_children], words[n_children:] % np.uint64(len(parents))
        children = [parents[int(p)] + (int(tau),) for tau, p in zip(mutations, picks)]
        chains = candidates + children
        last = np.array([c[-1] if c else 0 for c in chains], dtype=np.uint64)
        return ChainPopulation(st.origin.copy(), st.sigma.copy(), last, np.ones(len(chains)), chains=chains)

    def _check_told(self, population: Population, fitness: np.ndarray) -> np.ndarray:
        if not isinstance(population, ChainPopulation):
            raise TypeError(f"tell expects the population returned by ask, got {type(population).__name__}")
        st = self.state
        parents = set(_unpack(st.parents, st.parent_lengths))
        candidates = _unpack(st.candidates, st.candidate_lengths)
        fresh = (np.array_equal(population.center, st.origin) and np.array_equal(population.sigma, st.sigma)
                 and len(population) == self.population
                 and list(population.chains[: len(candidates)]) == candidates
                 and all(c[:-1] in parents for c in population.chains[len(candidates):]))
        if not fresh:
            raise ValueError(STALE_POPULATION)
        return fitness_of(population, fitness)

    def _update(self, population: ChainPopulation, fitness: np.ndarray) -> dict[str, float]:
        st = self.state
        chains = population.chains
        n_old = int(st.candidate_lengths.size)
        # Stable sort on −f: equal fitness keeps member order (candidates first), so selection is deterministic.
        order = np.argsort(-fitness, kind="stable")
        elite = int(np.argmax(fitness[:n_old]))  # the first of equal bests
        rest = [int(i) for i in order if i != elite][: self.n_candidates - 1]
        st.parents, st.parent_lengths = _pack([chains[int(i)] for i in order[: self.n_parents]])
        st.candidates, st.candidate_lengths = _pack([chains[elite]] + [chains[i] for i in rest])
        st.mean = make_chain_member(st.origin, st.sigma, chains[elite])
        return {"elite_fitness": float(fitness[elite]), "elite_age": float(len(chains[elite])),
                "parent_fitness_mean": float(fitness[order[: self.n_parents]].mean())}

    def load_state_dict(self, d: Mapping[str, np.ndarray]) -> None:
        # The chains grow by one seed per generation, so their arrays take the checkpoint's shapes.
        before = self.state
        shaped = {key: np.zeros(np.shape(d[key]), dtype=getattr(before, key).dtype) for key in _CHAIN_KEYS if key in d}
        self.state = dataclasses.replace(before, **shaped)
        try:
            super().load_state_dict(d)
            for chains, lengths, most in (("parents", "parent_lengths", self.n_parents),
                                          ("candidates", "candidate_lengths", self.n_candidates)):
                packed, n = getattr(self.state, chains), getattr(self.state, lengths)
                if packed.ndim != 2 or not 1 <= packed.shape[0] <= most or n.shape != packed.shape[:1] \
                        or np.any(n < 0) or np.any(n > packed.shape[1]):
                    raise ValueError(f"state[{chains!r}] and state[{lengths!r}] are not up to {most} seed chains "
                                     f"with their lengths (shapes {packed.shape} and {n.shape})")
        except ValueError:
            self.state = before
            raise
