"""The suite every evaluator must pass (issue #11 §5). Each test takes `make_evaluator(sides, workers,
runner=None)`; a new evaluator joins by adding its factory to EVALUATORS. RayPool runs on the session's
local Ray instance (conftest.py); without Ray installed its half of the suite is skipped."""

import functools
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.evaluate import (Distribution, EpisodeJob, ExplicitMember, LocalPool, Opponent, SeededMember,
                            SampleResult)
from swarm_evolve.layout import policy_layout
from swarm_evolve.optim import make_member
from swarm_evolve.sim import Simulator
from swarm_evolve.evaluate.ray_pool import RayPool
from tests.train.crashing_runner import crash_once_at

MISSION = Path(__file__).parents[1] / "train" / "missions" / "train_small.yaml"
TWO_TEAMS = Path(__file__).parent / "missions" / "two_policies.yaml"

# Tests hold up to two pools (four actors) at once, on a Ray instance of two CPUs.
EVALUATORS = {"local": LocalPool, "ray": functools.partial(RayPool, cpus_per_actor=0.5)}


@pytest.fixture(params=sorted(EVALUATORS))
def make_evaluator(request):
    if request.param == "ray":
        request.getfixturevalue("ray_cluster")
    opened = []

    def make(sides, workers, runner=None):
        evaluator = EVALUATORS[request.param](sides, workers, runner=runner)
        opened.append(evaluator)
        return evaluator

    yield make
    for evaluator in opened:
        evaluator.close()


@pytest.fixture(scope="module")
def sim():
    return Simulator(MISSION)


@pytest.fixture(scope="module")
def sides(sim):
    return {"blue": policy_layout(sim, "attack")}


@pytest.fixture(scope="module")
def distribution(sides):
    size = sides["blue"].size
    centre = np.random.default_rng(0).normal(0.0, 0.3, size)
    return Distribution(centre, np.full(size, 0.2))


def seeded_jobs(n=7, episodes=2):
    # Distinct seeds per job, mirrored pairs sharing a noise seed, as ES asks for them.
    return [EpisodeJob(i, "blue", SeededMember(100 + i // 2, 1.0 if i % 2 == 0 else -1.0),
                       tuple(range(10 * i, 10 * i + episodes))) for i in range(n)]


def scores(results):
    return [(r.index, r.scores, r.stats) for r in results]


def test_results_come_back_in_job_order(make_evaluator, sides, distribution):
    jobs = seeded_jobs()[::-1]  # indices descending: order must follow the list, not the index
    results = make_evaluator(sides, 2).evaluate(jobs, {"blue": distribution})
    assert [r.index for r in results] == [j.index for j in jobs]
    assert all(isinstance(r, SampleResult) and len(r.scores["blue"]) == 2 for r in results)


def test_seeded_members_are_the_episodes_of_their_vectors(make_evaluator, sides, distribution, sim):
    job = seeded_jobs(2, 1)[1]
    result = make_evaluator(sides, 1).evaluate([job], {"blue": distribution})[0]
    vector = make_member(distribution.centre, distribution.sigma, 100, -1.0)
    alone = sim.run(seed=job.seeds[0], policies={"attack": vector.astype(np.float32)})
    assert result.scores["blue"] == [alone.teams["blue"].score]


def test_one_and_two_workers_give_identical_results(make_evaluator, sides, distribution):
    jobs = seeded_jobs()
    one = make_evaluator(sides, 1).evaluate(jobs, {"blue": distribution})
    two = make_evaluator(sides, 2).evaluate(jobs, {"blue": distribution})
    assert scores(one) == scores(two)
    assert len({r.scores["blue"][0] for r in one}) > 1  # the members really differ


def test_explicit_and_seeded_members_of_one_vector_agree(make_evaluator, sides, distribution):
    seeded = seeded_jobs(4)
    explicit = [EpisodeJob(j.index, "blue", ExplicitMember(make_member(distribution.centre, distribution.sigma,
                                                                       j.member.noise_seed, j.member.sign)), j.seeds)
                for j in seeded]
    evaluator = make_evaluator(sides, 2)
    assert scores(evaluator.evaluate(seeded, {"blue": distribution})) == scores(evaluator.evaluate(explicit))


def test_a_crashed_workers_jobs_run_again(make_evaluator, sides, distribution, tmp_path):
    jobs = seeded_jobs()
    reference = make_evaluator(sides, 2).evaluate(jobs, {"blue": distribution})
    flag = tmp_path / "crash-now"
    flag.write_text("")
    crashing = make_evaluator(sides, 2, runner=functools.partial(crash_once_at, str(flag)))
    results = crashing.evaluate(jobs, {"blue": distribution})
    assert not flag.exists(), "the crash never happened"
    assert scores(results) == scores(reference)


def test_a_distribution_is_read_only_by_the_call_it_came_with(make_evaluator, sides, distribution):
    evaluator = make_evaluator(sides, 1)
    first = evaluator.evaluate(seeded_jobs(2), {"blue": distribution})
    moved = Distribution(distribution.centre + 1.0, distribution.sigma)
    second = evaluator.evaluate(seeded_jobs(2), {"blue": moved})
    assert scores(first) != scores(second)
    assert scores(evaluator.evaluate(seeded_jobs(2), {"blue": distribution})) == scores(first)


def test_opponents_fill_their_own_sides(make_evaluator):
    sim = Simulator(TWO_TEAMS)
    sides = {"blue": policy_layout(sim, "blue_net"), "red": policy_layout(sim, "red_net")}
    rng = np.random.default_rng(1)
    blue, red = (rng.normal(0, 0.5, sides[s].size) for s in ("blue", "red"))
    job = EpisodeJob(0, "blue", ExplicitMember(blue), (3, 4), (Opponent("red", ExplicitMember(red)),))
    result = make_evaluator(sides, 1).evaluate([job])[0]
    alone = [sim.run(seed=s, policies={"blue_net": blue.astype(np.float32), "red_net": red.astype(np.float32)})
             for s in job.seeds]
    assert result.scores["red"] == [a.teams["red"].score for a in alone]
    assert result.scores["blue"] == [a.teams["blue"].score for a in alone]


@pytest.mark.parametrize("job, fragment", [
    (EpisodeJob(0, "green", ExplicitMember(np.zeros(3)), (1,)), "unknown side 'green'"),
    (EpisodeJob(0, "blue", ExplicitMember(np.zeros(3)), (1,)), "does not fit side 'blue'"),
    (EpisodeJob(0, "blue", SeededMember(1, 1.0), (1,)), "needs its distribution published"),
    (EpisodeJob(0, "blue", SeededMember(1, 1.0), ()), "no episode seeds"),
])
def test_bad_jobs_are_refused_before_they_run(make_evaluator, sides, job, fragment):
    with pytest.raises(ValueError, match=fragment):
        make_evaluator(sides, 1).evaluate([job])


def test_a_task_batches_each_members_episodes_and_never_episodes_of_different_members(sides, distribution):
    # Ray's tasks carry up to 50 episodes; a worker runs each job's (one member's) episodes ROLLOUT_BATCH at
    # a time, since a lockstep batch pays only when its episodes share weights (docs/performance.md), and
    # the split changes no result (each episode has the bits it has alone).
    from swarm_evolve.evaluate.context import ROLLOUT_BATCH, EvaluationContext, run_jobs

    widths = []

    def recording(sim, members, seeds, gains):
        widths.append(len(seeds))
        return sim.rollout(members, seeds, gains=gains)

    batched, single = EvaluationContext(sides, recording), EvaluationContext(sides)
    batched.distributions = single.distributions = {"blue": distribution}
    jobs = seeded_jobs(7, 5)  # 35 episodes of 7 members
    together = run_jobs(batched, jobs)
    assert widths == [5] * 7
    assert scores(together) == [s for job in jobs for s in scores(run_jobs(single, [job]))]

    widths.clear()
    long_job = EpisodeJob(0, "blue", SeededMember(100, 1.0), tuple(range(35)))  # 35 episodes of one member
    alone = run_jobs(batched, [long_job])
    assert widths == [ROLLOUT_BATCH, ROLLOUT_BATCH, 35 - 2 * ROLLOUT_BATCH]
    one_at_a_time = [run_jobs(single, [EpisodeJob(0, "blue", SeededMember(100, 1.0), (seed,))])[0] for seed in range(35)]
    assert alone[0].scores["blue"] == [r.scores["blue"][0] for r in one_at_a_time]
    assert alone[0].stats == [r.stats[0] for r in one_at_a_time]
