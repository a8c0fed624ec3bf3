"""The observation bounds, the global state for centralised critics, and the constructors users look for
(issue #28 §1)."""

import warnings

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test

import swarm_evolve.env
from swarm_evolve.env import ParallelEnv
from swarm_evolve.env.spaces import STATE_FIELDS


def random_episode(env, seed):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    seen, states = [obs], [env.state()]
    while env.agents:
        obs, *_ = env.step({a: rng.uniform(-1, 1, 3) for a in env.agents})
        seen.append(obs)
        states.append(env.state())
    return seen, states


@pytest.mark.parametrize("mission", ["base_attack_small", "team_match_small"])
def test_bounds_are_finite_and_hold_every_observation(mission):
    env = ParallelEnv(mission, controlled=("blue", "red") if mission == "team_match_small" else ("blue",),
                      overrides=["run.duration=20"])
    space = env.observation_space(env.possible_agents[0])
    assert np.isfinite(space.low).all() and np.isfinite(space.high).all()
    angles = np.flatnonzero(space.high == 1.0)
    assert list(angles[:3]) == [3, 4, 5] and len(angles) == 3 + 5 * 3  # own and ally angles / π
    seen, states = random_episode(env, 4)
    for obs in seen:
        for agent, o in obs.items():
            assert space.contains(o), agent
    assert all(env.state_space.contains(s) for s in states)


def test_api_test_warns_of_no_infinite_bounds():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        parallel_api_test(ParallelEnv("base_attack_small", overrides=["run.duration=5"]), num_cycles=100)
    assert not [w for w in caught if "inf" in str(w.message)], [str(w.message) for w in caught]


def test_state_has_every_agent_of_the_mission_and_the_clock():
    env = ParallelEnv("base_attack_small", overrides=["run.duration=10"])
    env.reset(seed=2)
    model, width = env.simulator.model, len(STATE_FIELDS)
    assert env.state_space.shape == (model.n_agent * width + 1,) == (14 * 10 + 1,)
    for _ in range(30):
        env.step({a: [0.0, 0.0, 1.0] for a in env.agents})
    state = env.state()
    rows = state[:-1].reshape(model.n_agent, width)
    episode = env.episode
    # Red's defenders are in the state too (a critic sees the whole fight), in engine row order.
    np.testing.assert_array_equal(rows[:, 0], episode.alive.astype(np.float32))
    live = episode.alive
    np.testing.assert_array_equal(rows[live, 1:4], (episode.pos[live] / 100.0).astype(np.float32))
    np.testing.assert_array_equal(rows[live, 4:7], (episode.vel[live] / 10.0).astype(np.float32))
    assert (rows[~live] == 0).all()
    assert state[-1] == np.float32(30 / model.max_steps)


def test_state_before_reset_is_an_error():
    with pytest.raises(ValueError, match="reset"):
        ParallelEnv("base_attack_small").state()


def test_constructors():
    par = swarm_evolve.env.parallel_env("base_attack_small", overrides=["run.duration=5"])
    assert isinstance(par, ParallelEnv)
    aec = swarm_evolve.env.env("base_attack_small", overrides=["run.duration=5"])
    api_test(aec, num_cycles=60)
    aec.reset(seed=1)
    assert aec.state().shape == par.state_space.shape
    assert aec.possible_agents == par.possible_agents
