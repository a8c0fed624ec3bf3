"""Bad input gets one clear error naming what was expected."""

import numpy as np
import pytest

from swarm_evolve.env import ParallelEnv
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"


@pytest.fixture(scope="module")
def env():
    return ParallelEnv(SMALL)


def actions(env, value=(0.0, 0.0, 0.0)):
    return {agent: np.array(value) for agent in env.agents}


def test_an_unknown_team(env):
    with pytest.raises(ValueError, match="controlled team 'green' is not in mission base_attack_small; expected some "
                                         "of blue, red"):
        ParallelEnv(SMALL, controlled=("green",))


def test_an_unknown_reward_mode():
    with pytest.raises(ValueError, match="reward must be one of 'team', 'agent', got 'kills'"):
        ParallelEnv(SMALL, reward="kills")


def test_a_policy_for_a_controlled_team():
    with pytest.raises(ValueError, match="team 'blue' is controlled by the env's actions"):
        ParallelEnv(SMALL, policies={"blue": np.zeros(3, np.float32)})


def test_an_unknown_render_mode():
    with pytest.raises(ValueError, match="render_mode must be None, 'rgb_array' or 'human', got 'movie'"):
        ParallelEnv(SMALL, render_mode="movie")


def test_stepping_before_reset():
    with pytest.raises(ValueError, match="call reset"):
        ParallelEnv(SMALL).step({})


def test_a_wrong_action_shape(env):
    env.reset(seed=1)
    bad = actions(env)
    bad["blue_2"] = np.zeros(2)
    with pytest.raises(ValueError, match=r"each action must be 3 numbers \(shape \(3,\)\); got blue_2: \(2,\)"):
        env.step(bad)


def test_a_missing_or_unknown_agent(env):
    env.reset(seed=1)
    missing = actions(env)
    del missing["blue_4"]
    with pytest.raises(ValueError, match="no action for blue_4"):
        env.step(missing)
    extra = actions(env)
    extra["red_0"] = np.zeros(3)
    with pytest.raises(ValueError, match="no agent named red_0"):
        env.step(extra)


def test_non_finite_actions(env):
    env.reset(seed=1)
    bad = actions(env)
    bad["blue_1"] = np.array([0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="actions must be finite; blue_1"):
        env.step(bad)


def test_actions_are_clipped_to_the_box(env):
    obs_clipped = obs_in_box = None
    for value, out in ((5.0, "clipped"), (1.0, "in_box")):
        env.reset(seed=1)
        for _ in range(20):
            obs, *_ = env.step(actions(env, (value, -value, value)))
        if out == "clipped":
            obs_clipped = obs
        else:
            obs_in_box = obs
    for agent in obs_in_box:
        np.testing.assert_array_equal(obs_clipped[agent], obs_in_box[agent])


def test_an_unknown_agent_name_for_a_space(env):
    with pytest.raises(KeyError, match="no agent 'red_0'; expected one of blue_0"):
        env.action_space("red_0")

