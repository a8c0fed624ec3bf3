"""NS-ES and NSR-ES (Conti et al. 2018, "Improving Exploration in Evolution Strategies for Deep RL via a
Population of Novelty-Seeking Agents", Alg. 1-3) on the ask/tell interface.

A meta-population of M agents, each an ES mean θ^m with its own Adam moments, shares an archive A of
behaviour characterisations (BCs, optim/behaviour.py). Novelty is the mean distance to the k nearest BCs
in the archive (Sec. 2.2):

    N(b, A) = (1/k) Σ_{j ∈ kNN(b, A)} ||b − b_j||

Each iteration one agent is chosen with probability N(b^m, A) / Σ_m' N(b^m', A) (Alg. 1; uniform while every
novelty is 0), its N mirrored members θ^m + σ ε_i are played, and it steps along

    NS-ES  (Alg. 2):  g = (1 / (N σ)) Σ_i S(N_i) ε_i
    NSR-ES (Alg. 3):  g = (1 / (N σ)) Σ_i ½ (S(J_i) + S(N_i)) ε_i

with S the centred ranks, N_i the novelty of member i's BC against the archive, J_i its fitness, and the
step taken by Adam as in ES (es.py). The agent's BC b^m is then added to the archive. One departure from
the paper, to spend no extra episodes on the centre: b^m is the mean of its members' BCs (they lie within σ
of θ^m), measured in the generation that sampled around θ^m, so an agent's BC lags its last step by one
visit. Until every agent has been visited once, the agents are visited in turn; all start at x0.

``mean``, what tests and policy files use, is the agent whose last generation scored the best mean fitness.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .base import (STALE_POPULATION, Optimizer, check_count, check_number, check_population, check_x0, fitness_stats,
                   reject_unknown, seeds_and_signs)
from .behaviour import DEFAULT_BEHAVIOUR, check_behaviour
from .es import ES, adam_step
from .population import Population
from .shaping import centered_ranks, check_fitness


@dataclass
class NoveltyState:
    agents: np.ndarray         # (M, P): each agent's θ^m
    adam_m: np.ndarray         # (M, P): each agent's Adam first moment
    adam_v: np.ndarray         # (M, P): each agent's Adam second moment
    agent_steps: np.ndarray    # (M,) int64: Adam steps each agent has taken (0: not yet visited)
    agent_fitness: np.ndarray  # (M,): mean fitness of each agent's last generation (0 until visited)
    agent_bc: np.ndarray       # (M, d): each agent's BC (d = 0 until the first tell)
    archive: np.ndarray        # (A, d): the archive, one BC per tell, in order
    sigma: np.ndarray          # 0-d: σ
    iteration: np.ndarray      # 0-d int64


@dataclass(eq=False)
class AgentPopulation(Population):
    """An ES generation around one agent of the meta-population: `agent` says which."""

    agent: int = 0


def novelty(behaviours: np.ndarray, archive: np.ndarray, k: int) -> np.ndarray:
    """(N,): the mean distance of each BC row to its k nearest archive entries (all of them when fewer)."""
    if archive.shape[0] == 0:
        return np.zeros(behaviours.shape[0])
    distances = np.linalg.norm(behaviours[:, None, :] - archive[None, :, :], axis=2)
    nearest = np.sort(distances, axis=1)[:, : min(k, archive.shape[0])]
    return nearest.mean(axis=1)


class NoveltyES(Optimizer):
    """The meta-population shared by NS-ES and NSR-ES; ``reward_weight`` is 0 for NS-ES and ½ for NSR-ES."""

    name = "novelty"
    mirrored = True  # always: the members are mirrored pairs (ε, −ε), as ES's
    reward_weight = 0.0
    DEFAULTS = ES.DEFAULTS  # ES's, untuned for novelty search (docs/tuning.md)

    def __init__(
        self,
        x0: np.ndarray,
        *,
        population: int,
        sigma: float,
        lr: float,
        agents: int = 3,
        k: int = 10,
        behaviour: str = DEFAULT_BEHAVIOUR,
        **unknown: object,
    ) -> None:
        reject_unknown(type(self), unknown)
        mean = check_x0(x0)
        self.population = check_population(population, mirrored=True)
        sigma = check_number("sigma", sigma, low=0.0, low_inclusive=False)
        self.lr = check_number("lr", lr, low=0.0, low_inclusive=False)
        self.n_agents, self.k = check_count("agents", agents), check_count("k", k)
        self.behaviour = check_behaviour(behaviour)  # what the training loop measures and passes to tell
        m = self.n_agents
        self.state = NoveltyState(
            agents=np.tile(mean, (m, 1)), adam_m=np.zeros((m, mean.size)), adam_v=np.zeros((m, mean.size)),
            agent_steps=np.zeros(m, dtype=np.int64), agent_fitness=np.zeros(m),
            agent_bc=np.zeros((m, 0)), archive=np.zeros((0, 0)), sigma=np.asarray(sigma, dtype=np.float64),
            iteration=np.asarray(0, dtype=np.int64))

    @property
    def best_agent(self) -> int:
        st = self.state
        visited = st.agent_steps > 0
        if not visited.any():
            return 0
        return int(np.argmax(np.where(visited, st.agent_fitness, -np.inf)))  # the first of equal bests

    @property
    def mean(self) -> np.ndarray:
        return self.state.agents[self.best_agent].copy()

    @property
    def dim(self) -> int:
        return int(self.state.agents.shape[1])

    def population_size(self) -> int:
        return self.population

    def _sampling_sigma(self) -> np.ndarray:
        return self.state.sigma

    def choose_agent(self, seed_sequence: np.random.SeedSequence) -> int:
        st = self.state
        unvisited = np.flatnonzero(st.agent_steps == 0)
        if unvisited.size:
            return int(unvisited[0])
        weights = novelty(st.agent_bc, st.archive, self.k)
        # A draw of its own: a sequence hashed from the given one's words, under a spawn key the member seeds lack.
        u = np.random.default_rng(np.random.SeedSequence(seed_sequence.generate_state(4), spawn_key=(1,))).random()
        if weights.sum() <= 0.0:
            return min(int(u * self.n_agents), self.n_agents - 1)
        return min(int(np.searchsorted(np.cumsum(weights / weights.sum()), u, side="right")), self.n_agents - 1)

    def ask(self, seed_sequence: np.random.SeedSequence) -> AgentPopulation:
        seeds, signs = seeds_and_signs(seed_sequence, self.population, mirrored=True)
        agent = self.choose_agent(seed_sequence)
        return AgentPopulation(self.state.agents[agent].copy(), self.state.sigma.copy(), seeds, signs, agent=agent)

    def tell(self, population: Population, fitness: np.ndarray, behaviour: np.ndarray | None = None) -> dict:
        """As Optimizer.tell, plus `behaviour`: (N, d), each member's BC (a NaN row: a skipped member, whose
        novelty is then the median of the others', as train/skipped.py does for fitness)."""
        st = self.state
        if not isinstance(population, AgentPopulation):
            raise TypeError(f"tell expects the population returned by ask, got {type(population).__name__}")
        agent = population.agent
        if not (0 <= agent < self.n_agents and np.array_equal(population.center, st.agents[agent])
                and np.array_equal(population.sigma, st.sigma) and len(population) == self.population):
            raise ValueError(STALE_POPULATION)
        try:
            f = check_fitness(fitness)
        except ValueError as err:
            raise ValueError(f"tell: {err}") from None
        if f.size != self.population:
            raise ValueError(f"fitness has {f.size} entries but the population has {self.population} members")
        b = self._checked_behaviour(behaviour)
        evaluated = np.all(np.isfinite(b), axis=1)
        pairs = np.repeat(evaluated.reshape(-1, 2).all(axis=1), 2)
        if not pairs.any():
            raise ValueError("tell: every member's behaviour is missing")
        archive = st.archive if st.archive.size else np.zeros((0, b.shape[1]))
        nov = np.where(pairs, novelty(np.where(evaluated[:, None], b, 0.0), archive, self.k), 0.0)
        nov = np.where(pairs, nov, np.median(nov[pairs]))
        shaped = (1.0 - self.reward_weight) * centered_ranks(nov) + self.reward_weight * centered_ranks(f)
        grad = population.weighted_noise_sum(shaped) / (f.size * float(st.sigma))
        steps = int(st.agent_steps[agent]) + 1
        step, m, v = adam_step(grad, st.adam_m[agent], st.adam_v[agent], steps, self.lr)
        # Fresh arrays, not writes into the old ones: a refused tell must leave the state as it was.
        agents, adam_m, adam_v = st.agents.copy(), st.adam_m.copy(), st.adam_v.copy()
        agents[agent], adam_m[agent], adam_v[agent] = st.agents[agent] + step, m, v
        agent_bc = st.agent_bc if st.agent_bc.size else np.zeros((self.n_agents, b.shape[1]))
        agent_bc = agent_bc.copy()
        agent_bc[agent] = b[evaluated].mean(axis=0)
        agent_fitness, agent_steps = st.agent_fitness.copy(), st.agent_steps.copy()
        agent_fitness[agent], agent_steps[agent] = f.mean(), steps
        self.state = dataclasses.replace(
            st, agents=agents, adam_m=adam_m, adam_v=adam_v, agent_steps=agent_steps, agent_fitness=agent_fitness,
            agent_bc=agent_bc, archive=np.vstack([archive, agent_bc[agent][None, :]]),
            iteration=np.asarray(st.iteration + 1, dtype=np.int64))
        return {"iteration": float(self.iteration - 1), "population": float(f.size), "agent": float(agent),
                "novelty_mean": float(nov.mean()), "archive_size": float(self.state.archive.shape[0]),
                "lr": self.lr, "grad_norm": float(np.linalg.norm(grad)), "update_norm": float(np.linalg.norm(step)),
                "param_norm": float(np.linalg.norm(self.mean)), "sigma_mean": float(st.sigma),
                "sigma_min": float(st.sigma), "sigma_max": float(st.sigma), **fitness_stats(f)}

    def _checked_behaviour(self, behaviour) -> np.ndarray:
        if behaviour is None:
            raise ValueError(f"tell: {self.name} needs each member's behaviour characterisation (behaviour=)")
        b = np.asarray(behaviour, dtype=np.float64)
        d = self.state.archive.shape[1] if self.state.archive.size else None
        if b.ndim != 2 or b.shape[0] != self.population or b.shape[1] < 1 or (d is not None and b.shape[1] != d):
            expected = f"({self.population}, {d if d is not None else 'd'})"
            raise ValueError(f"tell: behaviour must have shape {expected}, got {b.shape}")
        if np.any(np.isinf(b)) or np.any(np.isnan(b) & ~np.all(np.isnan(b), axis=1, keepdims=True)):
            raise ValueError("tell: behaviour rows must be finite, or all NaN for a skipped member")
        return b

    def load_state_dict(self, d: Mapping[str, np.ndarray]) -> None:
        # The archive grows by one BC per tell and d, the BC's size, is set by the first tell.
        before = self.state
        shaped = {key: np.zeros(np.shape(d[key])) for key in ("archive", "agent_bc") if key in d}
        self.state = dataclasses.replace(before, **shaped)
        try:
            super().load_state_dict(d)
            st = self.state
            if st.archive.ndim != 2 or st.agent_bc.shape != (self.n_agents, st.archive.shape[1]):
                raise ValueError(f"state['archive'] {st.archive.shape} and state['agent_bc'] {st.agent_bc.shape} "
                                 f"are not BCs of one size for {self.n_agents} agents")
        except ValueError:
            self.state = before
            raise


class NSES(NoveltyES):
    """NS-ES (Conti et al. 2018, Alg. 2): each agent steps on novelty alone."""

    name = "ns_es"
    reward_weight = 0.0


class NSRES(NoveltyES):
    """NSR-ES (Conti et al. 2018, Alg. 3): each agent steps on the mean of the centred ranks of reward and novelty."""

    name = "nsr_es"
    reward_weight = 0.5
