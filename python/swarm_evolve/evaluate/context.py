"""`run_jobs(context, jobs)`: the pure function every evaluator runs, wherever it runs it.

A job's result depends only on the mission, the sides' layouts, the published distributions and the job:
the compiled simulators are a cache, and `Simulator.rollout` gives each episode the bits it has alone,
so results do not depend on which jobs share a call, a worker or a machine.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Mapping

import numpy as np

from swarm_evolve.evaluate.chain_cache import ChainCache
from swarm_evolve.evaluate.jobs import (ChainMember, Distribution, EpisodeJob, ExplicitMember, SampleResult,
                                        SeededMember)
from swarm_evolve.layout import Layout, WeightBlock
from swarm_evolve.optim import make_member


# Episodes of one member that a rollout runs in lockstep: they share each policy product, which pays
# (base_attack, B 4-16: 1.09-1.10x B = 1), while past about 16 the batch's observations and activations no
# longer fit the L2 cache beside the weights. Episodes of different members share nothing and a batch of
# them only crowds the cache (B 16: 0.87x), so each job (one member) has rollouts of its own
# (docs/performance.md).
ROLLOUT_BATCH = 16


def rollout(sim, members: list[dict], seeds: list[int], gains: list[dict]):
    """The default runner: the simulator's batched rollout. Tests pass one that crashes a worker."""
    return sim.rollout(members, seeds, gains=gains)


class EvaluationContext:
    """The sides' layouts, the distributions published for this iteration and the compiled mission.

    One compiled mission serves every member: a member's gains are written into its episodes' plugins by the
    engine (Simulator.rollout's `gains`), so members with different gains share the Model and a batch.
    """

    def __init__(self, sides: Mapping[str, Layout], runner=None):
        layouts = list(sides.values())
        if not layouts or any(layout.mission != layouts[0].mission for layout in layouts):
            raise ValueError(f"sides {', '.join(sides)} compile different missions; their layouts must share one")
        filled = [b.policy for layout in layouts for b in layout.blocks if isinstance(b, WeightBlock)]
        if len(set(filled)) != len(filled):
            raise ValueError(f"sides {', '.join(sides)} fill the same network twice ({', '.join(filled)})")
        self.sides = dict(sides)
        self.mission = layouts[0].mission
        self.runner = runner or rollout
        self.distributions: dict[str, Distribution] = {}
        self._chains = {side: ChainCache() for side in self.sides}
        self._simulator = None

    def vector(self, side: str, member) -> np.ndarray:
        if isinstance(member, ExplicitMember):
            return np.asarray(member.vector, dtype=np.float64)
        distribution = self.distributions.get(side)
        if distribution is None:
            raise ValueError(f"side '{side}' has no published distribution to rebuild a seeded member from")
        if isinstance(member, ChainMember):
            return self._chains[side].member(distribution.centre, distribution.sigma, member.chain)
        if member.sign == 0.0:
            return distribution.centre
        return make_member(distribution.centre, distribution.sigma, member.noise_seed, member.sign)

    @property
    def simulator(self):
        """The mission, compiled on first use."""
        if self._simulator is None:
            from swarm_evolve.sim import Simulator

            self._simulator = Simulator(self.mission)
        return self._simulator


def _episode_inputs(context: EvaluationContext, job: EpisodeJob) -> tuple[dict, dict]:
    """The job's {policy: float32 weights} and {GainTarget: value}, from every side it fills."""
    policies, gains = {}, {}
    for side, member in ((job.side, job.member), *((o.side, o.member) for o in job.opponents)):
        layout = context.sides[side]
        vector = context.vector(side, member)
        policies.update(layout.policies(vector))
        gains.update(layout.gain_values(vector))
    return policies, gains


def run_jobs(context: EvaluationContext, jobs: list[EpisodeJob]) -> list[SampleResult]:
    """Runs the episodes of `jobs`, in job order: each job's (one member's) in rollouts of at most
    ROLLOUT_BATCH episodes, never a rollout across jobs."""
    started = time.perf_counter()
    results = []
    for job in jobs:
        member, gains = _episode_inputs(context, job)
        seeds = list(job.seeds)
        for b in range(0, len(seeds), ROLLOUT_BATCH):
            batch = seeds[b : b + ROLLOUT_BATCH]
            results += context.runner(context.simulator, [member] * len(batch), batch, [gains] * len(batch))
    per_episode = (time.perf_counter() - started) / max(sum(len(job.seeds) for job in jobs), 1)
    out = []
    for job in jobs:
        episodes, results = results[: len(job.seeds)], results[len(job.seeds):]
        out.append(_sample_result(job, episodes, per_episode * len(job.seeds)))
    return out


def run_job(context: EvaluationContext, job: EpisodeJob) -> SampleResult:
    return run_jobs(context, [job])[0]


def _sample_result(job: EpisodeJob, episodes: list, seconds: float) -> SampleResult:
    scores: dict[str, list[float]] = {}
    stats = []
    for result in episodes:
        stats.append({team: dataclasses.asdict(s) for team, s in result.teams.items()})
        for team, s in result.teams.items():
            scores.setdefault(team, []).append(s.score)
    return SampleResult(job.index, scores, stats, seconds)


def check_jobs(sides: Mapping[str, Layout], jobs, distributions: Mapping[str, Distribution]) -> None:
    """What an evaluator checks before dispatching, so a bad job fails here and not inside a worker."""
    for job in jobs:
        if not job.seeds:
            raise ValueError(f"job {job.index} has no episode seeds")
        for side, member in ((job.side, job.member), *((o.side, o.member) for o in job.opponents)):
            if side not in sides:
                raise ValueError(f"job {job.index}: unknown side '{side}'; expected one of {', '.join(sides)}")
            if isinstance(member, (SeededMember, ChainMember)) and side not in distributions:
                raise ValueError(f"job {job.index}: a seeded member of side '{side}' needs its distribution "
                                 f"published with the jobs")
            if isinstance(member, ExplicitMember) and np.shape(member.vector) != (sides[side].size,):
                raise ValueError(f"job {job.index}: a member of shape {np.shape(member.vector)} does not fit "
                                 f"side '{side}' ({sides[side].describe()})")
