"""PettingZoo's own checks, the env's spaces and names, and its lifecycle (deaths, truncation, ends)."""

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test, parallel_seed_test

from swarm_evolve.env import DEATH_CAUSES, ParallelEnv
from tests.conftest import MISSIONS

SMALL_MISSIONS = [MISSIONS / "base_attack_small.yaml", MISSIONS / "team_match_small.yaml"]


@pytest.mark.parametrize("mission", SMALL_MISSIONS, ids=lambda p: p.stem)
def test_pettingzoo_parallel_api(mission):
    parallel_api_test(ParallelEnv(mission), num_cycles=1000)


@pytest.mark.parametrize("mission", SMALL_MISSIONS, ids=lambda p: p.stem)
def test_pettingzoo_parallel_seed(mission):
    parallel_seed_test(lambda: ParallelEnv(mission, overrides=["run.duration=20"]))


def test_names_and_spaces():
    env = ParallelEnv(MISSIONS / "team_match_small.yaml", controlled=("red", "blue"))
    assert env.possible_agents == [f"blue_{k}" for k in range(10)] + [f"red_{k}" for k in range(10)]
    space = env.observation_space("red_3")
    assert space.shape == (env.simulator.model.obs_size,) == (102,) and space.dtype == np.float32
    action = env.action_space("blue_0")
    assert action.shape == (3,) and np.all(action.low == -1) and np.all(action.high == 1)
    obs, infos = env.reset(seed=5)
    assert set(obs) == set(infos) == set(env.possible_agents) == set(env.agents)
    assert all(o.shape == (102,) and o.dtype == np.float32 and space.contains(o) for o in obs.values())
    # Each agent's observation is its own engine row.
    np.testing.assert_array_equal(obs["red_3"], env.episode.obs[env.agent_row("red_3")])


def test_uncontrolled_agents_keep_their_autonomy():
    env = ParallelEnv(MISSIONS / "base_attack_small.yaml")
    autonomy = {e.team: e.autonomy.name for e in env.simulator.mission.entities}
    assert autonomy == {"blue": "external", "red": "defender"}
    assert env.possible_agents == [f"blue_{k}" for k in range(10)]


def zero_actions(env):
    return {agent: np.zeros(3, dtype=np.float32) for agent in env.agents}


def test_time_limit_truncates_every_live_agent():
    env = ParallelEnv(MISSIONS / "base_attack_small.yaml", overrides=["run.duration=1"])
    env.reset(seed=1)
    for step in range(10):
        assert env.agents
        _, _, terminations, truncations, _ = env.step(zero_actions(env))
    assert env.episode.done and env.agents == []
    assert all(truncations.values()) and not any(terminations.values())
    # No agent is left: an empty step does nothing (as PettingZoo's converted envs), an action is an error.
    assert env.step({}) == ({}, {}, {}, {}, {})
    with pytest.raises(ValueError, match="reset"):
        env.step({"blue_0": np.zeros(3)})
    with pytest.raises(ValueError, match="reset"):
        ParallelEnv(MISSIONS / "base_attack_small.yaml").step({})


def test_dead_agents_leave_with_their_cause_of_death():
    # Blue dives: each step commands a point 100 m ahead and 100 m below, so it flies into the ground.
    env = ParallelEnv(MISSIONS / "base_attack_small.yaml")
    env.reset(seed=3)
    causes = {}
    while env.agents:
        before = list(env.agents)
        _, _, terminations, truncations, infos = env.step({a: np.array([1.0, 0.0, -1.0]) for a in env.agents})
        for agent in before:
            assert all(isinstance(v, (int, float)) for v in infos[agent].values())  # numbers only
            if terminations[agent] and infos[agent]["death"]:
                causes[agent] = DEATH_CAUSES[infos[agent]["death"]]
                assert agent not in env.agents
            else:
                assert DEATH_CAUSES[infos[agent]["death"]] == "alive"
            assert infos[agent]["team_score"] == env.team_stats()["blue"].score
    assert causes, "nobody died"
    team = env.team_stats()["blue"]
    assert team == env.episode.result().teams["blue"]
    assert len(causes) == team.losses
    assert sum(c == "ground_collision" for c in causes.values()) == team.ground_collisions
    assert sum(c == "base_hit" for c in causes.values()) == team.base_hits


def test_same_seed_and_actions_give_the_same_bits():
    def play(env, seed):
        obs, _ = env.reset(seed=seed)
        rng = np.random.default_rng(0)
        trace = [np.stack(list(obs.values()))]
        while env.agents:
            obs, rewards, *_ = env.step({a: rng.uniform(-1, 1, 3) for a in env.agents})
            trace.append(np.stack(list(obs.values())) if obs else np.zeros((0, 102), np.float32))
            trace.append(np.array(list(rewards.values())))
        return trace

    env = ParallelEnv(MISSIONS / "team_match_small.yaml", overrides=["run.duration=15"])
    first, again, other = play(env, 7), play(env, 7), play(ParallelEnv(MISSIONS / "team_match_small.yaml",
                                                                        overrides=["run.duration=15"]), 8)
    assert len(first) == len(again)
    for a, b in zip(first, again):
        assert a.tobytes() == b.tobytes()
    assert first[0].tobytes() != other[0].tobytes()


def test_reset_without_a_seed_continues_a_reproducible_sequence():
    env = ParallelEnv(MISSIONS / "base_attack_small.yaml")
    env.reset(seed=11)
    first = [env.reset()[0]["blue_0"] for _ in range(3)]
    env.reset(seed=11)
    again = [env.reset()[0]["blue_0"] for _ in range(3)]
    for a, b in zip(first, again):
        np.testing.assert_array_equal(a, b)
    assert not np.array_equal(first[0], first[1])
