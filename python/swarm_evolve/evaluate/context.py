"""`run_jobs(context, jobs)`: the pure function every evaluator runs, wherever it runs it.

A job's result depends only on the mission, the sides' layouts, the published distributions and the job:
the compiled simulators are a cache, and `Simulator.rollout` gives each episode the bits it has alone,
so results do not depend on which jobs share a call, a worker or a machine.
"""

from __future__ import annotations

import dataclasses
import time
from collections import OrderedDict
from collections.abc import Mapping

import numpy as np

from swarm_evolve.evaluate.jobs import Distribution, EpisodeJob, ExplicitMember, SampleResult, SeededMember
from swarm_evolve.layout import Layout, WeightBlock, with_gains
from swarm_evolve.optim import make_member


# Episodes one rollout runs in lockstep, whatever a task carries: past about 16 the batch's observations and
# activations no longer fit the L2 cache beside the weights, and episodes get slower (docs/performance.md).
ROLLOUT_BATCH = 16


def rollout(sim, members: list[dict], seeds: list[int]):
    """The default runner: the simulator's batched rollout. Tests pass one that crashes a worker."""
    return sim.rollout(members, seeds)


class EvaluationContext:
    """The sides' layouts, the distributions published for this iteration and the compiled missions.

    Members whose gains differ from the mission's run on a recompiled mission (the Model is immutable);
    the last `cache_size` compilations are kept, keyed by the gain values, since a population's members
    all differ but an iteration's test evaluation and mirrored reruns repeat the centre's.
    """

    def __init__(self, sides: Mapping[str, Layout], runner=None, cache_size: int = 4):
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
        self._cache_size = cache_size
        self._simulators: OrderedDict[tuple, object] = OrderedDict()

    def vector(self, side: str, member) -> np.ndarray:
        if isinstance(member, ExplicitMember):
            return np.asarray(member.vector, dtype=np.float64)
        distribution = self.distributions.get(side)
        if distribution is None:
            raise ValueError(f"side '{side}' has no published distribution to rebuild a seeded member from")
        if member.sign == 0.0:
            return distribution.centre
        return make_member(distribution.centre, distribution.sigma, member.noise_seed, member.sign)

    def simulator(self, gains: tuple):
        """The mission compiled with these (target, value) gains; () is the mission itself."""
        from swarm_evolve.sim import Simulator

        sim = self._simulators.get(gains)
        if sim is None:
            sim = Simulator(with_gains(self.mission, dict(gains)) if gains else self.mission)
            self._simulators[gains] = sim
            if len(self._simulators) > self._cache_size:
                self._simulators.popitem(last=False)
        self._simulators.move_to_end(gains)
        return sim


def _episode_inputs(context: EvaluationContext, job: EpisodeJob) -> tuple[dict, tuple]:
    """The job's {policy: float32 weights} for Simulator.run and its gains, from every side it fills."""
    policies, gains = {}, {}
    for side, member in ((job.side, job.member), *((o.side, o.member) for o in job.opponents)):
        layout = context.sides[side]
        vector = context.vector(side, member)
        policies.update(layout.policies(vector))
        gains.update(layout.gain_values(vector))
    return policies, tuple(gains.items())


def run_jobs(context: EvaluationContext, jobs: list[EpisodeJob]) -> list[SampleResult]:
    """Runs `jobs`, batching the episodes of jobs that share a compiled mission into rollouts of at most
    ROLLOUT_BATCH episodes."""
    inputs = [_episode_inputs(context, job) for job in jobs]
    batches: dict[tuple, list[int]] = {}
    for j, (_, gains) in enumerate(inputs):
        batches.setdefault(gains, []).append(j)
    episodes: dict[int, list] = {}
    seconds: dict[int, float] = {}
    for gains, members in batches.items():
        members_per_episode = [inputs[j][0] for j in members for _ in jobs[j].seeds]
        seeds = [seed for j in members for seed in jobs[j].seeds]
        sim = context.simulator(gains)
        started = time.perf_counter()
        results = [result for b in range(0, len(seeds), ROLLOUT_BATCH)
                   for result in context.runner(sim, members_per_episode[b : b + ROLLOUT_BATCH],
                                                seeds[b : b + ROLLOUT_BATCH])]
        per_episode = (time.perf_counter() - started) / max(len(seeds), 1)
        for j in members:
            episodes[j], results = results[: len(jobs[j].seeds)], results[len(jobs[j].seeds):]
            seconds[j] = per_episode * len(jobs[j].seeds)
    return [_sample_result(job, episodes[j], seconds[j]) for j, job in enumerate(jobs)]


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
            if isinstance(member, SeededMember) and side not in distributions:
                raise ValueError(f"job {job.index}: a seeded member of side '{side}' needs its distribution "
                                 f"published with the jobs")
            if isinstance(member, ExplicitMember) and np.shape(member.vector) != (sides[side].size,):
                raise ValueError(f"job {job.index}: a member of shape {np.shape(member.vector)} does not fit "
                                 f"side '{side}' ({sides[side].describe()})")
