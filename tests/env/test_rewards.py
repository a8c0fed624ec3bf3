"""Driving the env reproduces the engine: a policy file's outputs through the env equal `swarm-run` with that
policy file to the bit, and the rewards add up to the team scores, in both reward modes."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve import policy as policy_files
from swarm_evolve.env import ParallelEnv
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"
MATCH = MISSIONS / "team_match_small.yaml"


def saved_policy(tmp_path, mission, name, seed):
    """A policy that flies somewhere (weights large enough to saturate some tanh units), saved as a file."""
    sim = swarm_evolve.Simulator(mission)
    rng = np.random.default_rng(seed)
    params = (sim.initial_params(name) * 3 + rng.normal(0, 0.02, sim.policies[name].n_params)).astype(np.float32)
    path = tmp_path / f"{name}.npz"
    policy_files.save(path, policy_files.Policy(params, sim.policies[name].layers, "tanh"))
    return path, params


def play_policy(env, policy_name, params, seed):
    """Steps the env to its end with the network's outputs as actions; returns the summed rewards per agent,
    every position frame, and the per-step rewards."""
    obs, _ = env.reset(seed=seed)
    model = env.simulator.model
    frames, totals, steps = [env.episode.pos.copy()], dict.fromkeys(env.possible_agents, 0.0), []
    while env.agents:
        names = list(env.agents)  # obs also holds the agents that just died
        out = model.policy_forward(policy_name, params, np.ascontiguousarray(np.stack([obs[a] for a in names]).T))
        obs, rewards, *_ = env.step(dict(zip(names, out.T)))
        frames.append(env.episode.pos.copy())
        steps.append(rewards)
        for agent, reward in rewards.items():
            totals[agent] += reward
    return totals, np.stack(frames), steps


def swarm_run(tmp_path, mission, seed, policies):
    exe = shutil.which("swarm-run") or str(Path(sys.executable).with_name("swarm-run"))
    replay = tmp_path / "reference.npz"
    args = [exe, str(mission), "-O", "run.duration=30", "--seed", str(seed), "--json", "--record", str(replay)]
    for team, path in policies.items():
        args += ["--policy", f"{team}={path}"]
    out = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    with np.load(replay) as recorded:
        return json.loads(out.stdout), recorded["pos"]


@pytest.mark.parametrize("reward", ["team", "agent"])
def test_policy_file_outputs_reproduce_swarm_run_and_rewards_sum_to_the_score(tmp_path, reward):
    path, params = saved_policy(tmp_path, SMALL, "attack", 0)
    env = ParallelEnv(SMALL, reward=reward, overrides=["run.duration=30"])
    totals, frames, steps = play_policy(env, "attack", params, seed=9)
    reference, pos = swarm_run(tmp_path, SMALL, 9, {"blue": path})

    result = env.episode.result()
    assert result.steps == reference["steps"]
    for team, stats in result.teams.items():
        assert reference["teams"][team] == pytest.approx(stats.__dict__, rel=0, abs=0), team
    np.testing.assert_array_equal(frames, pos)
    assert not np.allclose(frames[0], frames[-1])  # the policy flew somewhere
    if reward == "team":
        assert all(len(set(rewards.values())) == 1 for rewards in steps)  # every agent got the team's change
        summed = sum(next(iter(rewards.values())) for rewards in steps)
    else:
        summed = sum(totals.values())
    assert summed == pytest.approx(result.teams["blue"].score, rel=1e-9, abs=1e-12)


def test_the_other_team_flies_its_policy_file(tmp_path):
    blue_path, blue = saved_policy(tmp_path, MATCH, "blue_policy", 1)
    red_path, _ = saved_policy(tmp_path, MATCH, "red_policy", 2)
    env = ParallelEnv(MATCH, policies={"red": red_path}, overrides=["run.duration=30"])
    _, frames, steps = play_policy(env, "blue_policy", blue, seed=4)
    reference, pos = swarm_run(tmp_path, MATCH, 4, {"blue": blue_path, "red": red_path})
    np.testing.assert_array_equal(frames, pos)
    assert reference["teams"]["red"]["score"] == env.episode.result().teams["red"].score
    summed = sum(next(iter(rewards.values())) for rewards in steps)
    assert summed == pytest.approx(reference["teams"]["blue"]["score"], rel=1e-9, abs=1e-12)


def test_agent_rewards_split_the_team_reward_and_credit_the_killer(tmp_path):
    """Both reward modes on the same episode: each step, a team's agent rewards sum to its team reward, and
    an agent that scored a kill or a base hit got that weight more than the distance term alone."""
    _, params = saved_policy(tmp_path, MATCH, "blue_policy", 1)
    team_env = ParallelEnv(MATCH, controlled=("blue", "red"), reward="team", overrides=["run.duration=40"])
    agent_env = ParallelEnv(MATCH, controlled=("blue", "red"), reward="agent", overrides=["run.duration=40"])
    team_env.reset(seed=2)
    obs, _ = agent_env.reset(seed=2)
    weights = agent_env.simulator.mission.score.params
    credited = 0
    while agent_env.agents:
        names = list(agent_env.agents)
        out = agent_env.simulator.model.policy_forward("blue_policy", params,
                                                       np.ascontiguousarray(np.stack([obs[a] for a in names]).T))
        actions = dict(zip(names, out.T))
        _, team_rewards, *_ = team_env.step(actions)
        obs, agent_rewards, _, _, infos = agent_env.step(actions)
        for team in ("blue", "red"):
            members = [a for a in names if a.startswith(team)]
            if members:
                assert sum(agent_rewards[a] for a in members) == pytest.approx(team_rewards[members[0]], abs=1e-9)
        for agent in names:
            earned = weights["kill"] * infos[agent]["kills"] + weights["base_hit"] * infos[agent]["base_hits"]
            if earned:
                credited += 1
                # The rest is the distance term: a few metres a step, or its whole ~0.01 at death.
                assert agent_rewards[agent] == pytest.approx(earned, abs=0.05)
    assert credited > 0, "no kill or base hit happened to credit"
