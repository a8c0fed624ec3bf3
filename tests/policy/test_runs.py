"""Episodes driven by the neural autonomy: determinism, and the target-point mapping of docs/observations.md."""

import numpy as np
import pytest

from swarm_evolve import policy
from swarm_evolve.policy import PolicyError
from swarm_evolve.sim import Simulator
from tests.policy.conftest import NEURAL_SMALL, mission_tree

N = 71_003


def output_bias(o):
    """A policy whose every layer is zero except the output bias: it outputs tanh(bias) = o everywhere."""
    params = np.zeros(N, np.float32)
    params[-3:] = np.arctanh(np.asarray(o, np.float64))
    return params


def blue(replay, key):
    return np.asarray(replay[key])[:, :10]


def test_same_seed_and_params_give_the_same_episode():
    params = np.random.default_rng(5).normal(0, 0.1, N).astype(np.float32)
    a = Simulator(NEURAL_SMALL).run(seed=9, policies={"shared": params}, record=True)
    b = Simulator(NEURAL_SMALL).run(seed=9, policies={"shared": params}, record=True)
    assert a.teams == b.teams and a.steps == b.steps
    for key in ("pos", "vel", "att", "alive"):
        np.testing.assert_array_equal(np.asarray(a.replay[key]), np.asarray(b.replay[key]))
    other = Simulator(NEURAL_SMALL).run(seed=9, policies={"shared": -params}, record=True)
    assert not np.array_equal(np.asarray(other.replay["pos"]), np.asarray(a.replay["pos"]))


def test_params_do_not_leak_into_the_next_run():
    sim = Simulator(NEURAL_SMALL)
    fresh = sim.run(seed=4, record=True)
    sim.run(seed=4, policies={"shared": output_bias([0.5, 0.5, 0.0])})
    again = sim.run(seed=4, record=True)
    np.testing.assert_array_equal(np.asarray(fresh.replay["pos"]), np.asarray(again.replay["pos"]))


def test_zero_policy_flies_straight_ahead():
    result = Simulator(NEURAL_SMALL).run(seed=2, policies={"shared": np.zeros(N, np.float32)}, record=True)
    yaw, z = blue(result.replay, "att")[:, :, 2], blue(result.replay, "pos")[:, :, 2]
    alive = np.asarray(result.replay["alive"])[:, :10]
    assert alive.all()
    # The target point is the agent itself: heading stays the current yaw (atan2(0, 0) = 0), altitude holds.
    assert np.abs(yaw - yaw[0]).max() < 1e-3
    assert np.abs(z - z[0]).max() < 1.0
    assert np.abs(blue(result.replay, "pos")[-1, :, 1] - blue(result.replay, "pos")[0, :, 1]).max() < 1.0


def test_a_target_to_the_left_turns_left_and_up_climbs():
    result = Simulator(NEURAL_SMALL).run(seed=2, policies={"shared": output_bias([0.5, 0.5, 0.3])}, record=True)
    yaw, z = blue(result.replay, "att")[:, :, 2], blue(result.replay, "pos")[:, :, 2]
    turned = np.unwrap(yaw, axis=0)[30] - yaw[0]  # after 3 s
    assert np.all(turned > 0.2)  # counter-clockwise, i.e. left of the heading
    assert np.all(z[30] > z[0] + 1.0)


def test_public_code_mapping_sets_an_absolute_heading(write_tree):
    tree = mission_tree(NEURAL_SMALL)
    tree["entities"][0]["autonomy"]["output_mapping"] = "public_code"
    sim = Simulator(write_tree(tree))
    result = sim.run(seed=2, policies={"shared": output_bias([0.5, 0.0, 0.0])}, record=True)
    yaw = blue(result.replay, "att")[:, :, 2]
    assert np.abs(yaw[-1] - np.pi / 2).max() < 0.1  # heading pi * 0.5: north, whatever the start


def test_a_team_without_neural_entities_takes_no_policy(write_tree):
    tree = mission_tree(NEURAL_SMALL)
    tree["entities"][1]["autonomy"] = {"plugin": "straight"}
    tree["entities"][1].pop("policy")
    sim = Simulator(write_tree(tree))
    assert sim.policies["shared"].teams == ("blue",)
    with pytest.raises(PolicyError, match="team 'red' has no neural entities"):
        sim.run(policies={"red": np.zeros(N, np.float32)})
    sim.run(policies={"blue": policy.Policy(np.zeros(N, np.float32))})
