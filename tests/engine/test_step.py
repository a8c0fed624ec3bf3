"""The two-phase step, the `external` autonomy and Data's zero-copy views (the engine boundary)."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve import policy as policy_files
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"
EXTERNAL = ["entities.0.autonomy={plugin: external}", "run.duration=30"]


def trained_like_params(sim, seed=0):
    """A policy that flies somewhere: random weights large enough to saturate some tanh units."""
    rng = np.random.default_rng(seed)
    return (sim.initial_params("attack") * 3 + rng.normal(0, 0.02, sim.policies["attack"].n_params)).astype(np.float32)


def test_stepping_by_hand_equals_run():
    sim = swarm_evolve.Simulator(SMALL, ["run.duration=20"])
    params = trained_like_params(sim)
    ep = sim.episode(seed=4, policies={"blue": params})
    while not ep.done:
        ep.observe()
        ep.advance()
    assert ep.result().teams == sim.run(seed=4, policies={"blue": params}).teams


def test_a_stepped_episode_reports_its_seed():
    sim = swarm_evolve.Simulator(SMALL, ["run.duration=0.5", "run.seed=7"])
    ep = sim.episode(seed=12)
    assert isinstance(ep, swarm_evolve.Episode)
    ep.step()
    assert ep.seed == ep.result().seed == sim.run(seed=12).seed == 12
    assert sim.episode().result().seed == 7  # no seed given: the mission's


def test_external_policy_outputs_match_swarm_run_with_the_policy_file(tmp_path):
    """Blue flown by `external` from the network's outputs, computed outside the engine's policy stage
    between the two phases, ends exactly where `swarm-run --policy` ends with that policy file."""
    neural = swarm_evolve.Simulator(SMALL, ["run.duration=30"])
    params = trained_like_params(neural)
    path = tmp_path / "blue.npz"
    policy_files.save(path, policy_files.Policy(params, neural.policies["attack"].layers, "tanh"))

    external = swarm_evolve.Simulator(SMALL, EXTERNAL)
    blue = np.flatnonzero(np.asarray(external.model.agent_team) == 0)
    ep = external.episode(seed=9)
    frames = [ep.pos.copy()]
    while not ep.done:
        obs = ep.observe()
        out = external.model.policy_forward("attack", params, np.ascontiguousarray(obs[blue].T))
        ep.action[blue] = out.T
        ep.advance()
        frames.append(ep.pos.copy())
    stepped = ep.result()

    exe = shutil.which("swarm-run") or str(Path(sys.executable).with_name("swarm-run"))
    replay = tmp_path / "r.npz"
    out = subprocess.run([exe, str(SMALL), "-O", "run.duration=30", "--seed", "9", "--policy", f"blue={path}",
                          "--json", "--record", str(replay)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    reference = json.loads(out.stdout)
    assert reference["steps"] == stepped.steps
    for team, stats in stepped.teams.items():
        assert reference["teams"][team] == pytest.approx(stats.__dict__, rel=0, abs=0), team
    with np.load(replay) as recorded:
        np.testing.assert_array_equal(recorded["pos"], np.stack(frames))
    assert stepped.teams["blue"].shots + stepped.teams["blue"].losses > 0 or not np.allclose(frames[0], frames[-1])


def test_external_direct_commands_fly_the_commanded_heading():
    # Still air: with gusts the autopilot holds airspeed, and ground speed wanders with the wind.
    sim = swarm_evolve.Simulator(SMALL, ["entities.0.autonomy={plugin: external, input: commands}", "run.duration=40",
                                  "entities.1.count=1",
                                  "entities.0.motion={plugin: fixed_wing_6dof, gust_std: 0, actuator_noise: 0}"])
    blue = np.flatnonzero(np.asarray(sim.model.agent_team) == 0)
    ep = sim.episode(seed=1)
    while not ep.done:
        ep.observe()
        ep.action[blue] = [np.pi / 2, 150.0, 22.0]  # north, 150 m, 22 m/s
        ep.advance()
    live = blue[ep.alive[blue]]
    assert live.size > 0
    heading = np.arctan2(ep.vel[live, 1], ep.vel[live, 0])
    np.testing.assert_allclose(heading, np.pi / 2, atol=0.05)
    np.testing.assert_allclose(ep.pos[live, 2], 150.0, atol=5.0)
    np.testing.assert_allclose(np.linalg.norm(ep.vel[live], axis=1), 22.0, atol=0.2)


def test_views_are_zero_copy_and_read_only():
    sim = swarm_evolve.Simulator(SMALL)
    ep = sim.episode(seed=2)
    pos, obs, alive = ep.pos, ep.obs, ep.alive
    before = pos.copy()
    ep.step()
    assert not np.array_equal(before, pos)  # the same view shows the new state
    assert np.shares_memory(pos, ep.pos) and np.shares_memory(obs, ep.obs)
    assert pos.shape == (sim.n_agents, 3) and obs.shape == (sim.n_agents, sim.model.obs_size)
    assert alive.dtype == bool and ep.team.tolist() == list(sim.model.agent_team)
    for view in (pos, ep.vel, ep.att, obs, alive, ep.team, ep.policy_out, *ep.commands.values()):
        with pytest.raises(ValueError):
            view[0] = 0
    ep.action[0] = 0.5  # the one writeable buffer
    assert ep.time == pytest.approx(sim.model.dt) and ep.steps == 1


def test_observations_are_only_for_observing_agents():
    sim = swarm_evolve.Simulator(SMALL)
    ep = sim.episode(seed=2)
    obs = ep.observe()
    red = np.asarray(sim.model.agent_team) == 1
    assert np.all(obs[red] == 0) and np.all(np.abs(obs[~red]).sum(axis=1) > 0)


def test_an_ended_episode_refuses_to_step():
    ep = swarm_evolve.Simulator(SMALL, ["run.duration=0.2"]).episode(seed=1)
    ep.step()
    ep.step()
    assert ep.done
    ep.observe()  # observing the final state is allowed
    with pytest.raises(ValueError, match="ended"):
        ep.advance()
