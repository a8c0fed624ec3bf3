"""Batched rollouts: each episode equals the same episode run alone, to the bit, whatever its batch."""

import numpy as np
import pytest

import swarm_evolve
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"
MATCH = MISSIONS / "team_match_small.yaml"


def member(sim, name, seed):
    rng = np.random.default_rng(seed)
    return {name: (sim.initial_params(name) + rng.normal(0, 0.05, sim.policies[name].n_params)).astype(np.float32)}


@pytest.mark.parametrize("batch", [1, 3, 8])
def test_rollout_equals_runs_alone(batch):
    sim = swarm_evolve.Simulator(SMALL, ["run.duration=30"])
    shared = member(sim, "attack", 1)
    seeds = [11 + b for b in range(batch)]
    results = sim.rollout([shared] * batch, seeds, record=True)
    for seed, result in zip(seeds, results):
        alone = sim.run(seed=seed, policies=shared, record=True)
        assert result.teams == alone.teams and result.steps == alone.steps
        for key in ("pos", "att", "alive"):
            np.testing.assert_array_equal(result.replay[key], alone.replay[key])


def test_an_episode_does_not_depend_on_its_batch_mates():
    sim = swarm_evolve.Simulator(SMALL, ["run.duration=30"])
    a, b = member(sim, "attack", 1), member(sim, "attack", 2)
    mixed = sim.rollout([a, b, a, None, b], [5, 5, 6, 5, 7], record=True)
    alone = sim.rollout([a], [5], record=True)[0]
    assert mixed[0].teams == alone.teams
    np.testing.assert_array_equal(mixed[0].replay["pos"], alone.replay["pos"])
    assert mixed[1].teams == sim.run(seed=5, policies=b).teams
    assert mixed[3].teams == sim.run(seed=5).teams
    assert mixed[4].teams == sim.run(seed=7, policies=b).teams


def test_episodes_that_end_early_leave_the_batch():
    # team_eliminated ends some episodes before others; the rest go on unchanged.
    sim = swarm_evolve.Simulator(SMALL, ["run.duration=60", "entities.1.count=1"])
    shared = member(sim, "attack", 3)
    seeds = list(range(6))
    results = sim.rollout([shared] * 6, seeds)
    alone = [sim.run(seed=s, policies=shared) for s in seeds]
    assert [r.teams for r in results] == [r.teams for r in alone]
    assert [r.steps for r in results] == [r.steps for r in alone]


def test_two_policies_per_episode():
    sim = swarm_evolve.Simulator(MATCH, ["run.duration=20"])
    names = list(sim.policies)
    assert len(names) == 2
    members = [{names[0]: member(sim, names[0], i)[names[0]], names[1]: member(sim, names[1], 10 + i)[names[1]]}
               for i in range(3)]
    results = sim.rollout(members, [1, 2, 3])
    for m, seed, result in zip(members, [1, 2, 3], results):
        assert result.teams == sim.run(seed=seed, policies=m).teams


def test_mismatched_lengths_are_an_error():
    sim = swarm_evolve.Simulator(SMALL)
    with pytest.raises(ValueError, match="2 members for 1 seeds"):
        sim.rollout([None, None], [1])
