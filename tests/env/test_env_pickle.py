"""The env pickles and copies (issue #28 §1), as SuperSuit, SB3's SubprocVecEnv and RLlib copy envs into
workers: a copy made mid-episode continues to the same observations, rewards and positions, to the bit."""

import copy
import pickle

import numpy as np
import pytest

from swarm_evolve.env import ParallelEnv


def actions(env, rng):
    return {agent: rng.uniform(-1, 1, 3) for agent in env.agents}


def play_on(env, rng, steps: int) -> list:
    trace = []
    for _ in range(steps):
        if not env.agents:
            break
        obs, rewards, terminations, truncations, infos = env.step(actions(env, rng))
        trace.append((obs, rewards, terminations, truncations, infos, env.episode.pos.copy(), env.state()))
    return trace


def assert_same_trace(a, b):
    assert len(a) == len(b)
    for step_a, step_b in zip(a, b):
        for x, y in zip(step_a, step_b):
            if isinstance(x, dict):
                assert x.keys() == y.keys()
                for key in x:
                    if isinstance(x[key], np.ndarray):
                        assert x[key].tobytes() == y[key].tobytes()
                    else:
                        assert x[key] == y[key]
            else:
                assert x.tobytes() == y.tobytes()


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
@pytest.mark.parametrize("reward", ["team", "agent"])
def test_a_copy_made_mid_episode_continues_to_the_same_bits(how, reward):
    env = ParallelEnv("base_attack_small", reward=reward, overrides=["run.duration=15"])
    env.reset(seed=5)
    play_on(env, np.random.default_rng(1), 60)
    copied = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    assert copied.agents == env.agents
    original_trace = play_on(env, np.random.default_rng(2), 1000)
    copied_trace = play_on(copied, np.random.default_rng(2), 1000)
    assert not env.agents and original_trace  # both ran to the episode's end
    assert_same_trace(original_trace, copied_trace)
    assert copied.team_stats() == env.team_stats()


def test_a_copy_resets_to_the_same_episodes():
    # The seed sequence of reset() without a seed is part of the state too.
    env = ParallelEnv("team_match_small", overrides=["run.duration=5"])
    env.reset(seed=3)
    copied = pickle.loads(pickle.dumps(env))
    for _ in range(2):
        a, b = env.reset()[0], copied.reset()[0]
        assert all(a[k].tobytes() == b[k].tobytes() for k in a)


def test_a_fresh_env_pickles():
    env = pickle.loads(pickle.dumps(ParallelEnv("base_attack_small")))
    obs, _ = env.reset(seed=1)
    assert set(obs) == set(env.possible_agents)
