"""Inputs that look valid but asked for memory or time out of proportion (issue #33 §4): a recording of a
long run, agents crowded at one point, and a spawn box with room by volume but not by random draws."""

import time
import warnings

import pytest

import swarm_evolve
from swarm_evolve.cli import run as swarm_run
from swarm_evolve.mission import limits
from swarm_evolve.sim import Simulator
from tests.conftest import MISSIONS, one_agent_mission
from tests.fuzzing import run_sandboxed

SMALL = MISSIONS / "base_attack_small.yaml"


def test_a_recording_past_the_limit_is_refused_before_the_run_naming_its_size(monkeypatch):
    monkeypatch.setattr(limits, "physical_memory", lambda: 2**30)
    sim = Simulator(SMALL, ["run.duration=1e5"])
    with pytest.raises(swarm_evolve.MissionError) as info:
        sim.run(record=True)
    message = str(info.value)
    assert message.startswith(f"{SMALL}: run.duration: recording 100000 s at dt 0.1 s of 14 agents would take 1.0 GiB")
    assert "expected at most 0.5 GiB, half this machine's memory" in message
    with pytest.raises(swarm_evolve.MissionError, match="recording 3 episodes of 100000 s"):
        sim.rollout([None] * 3, [1, 2, 3], record=True)


def test_swarm_run_refuses_a_long_recording_with_one_line(monkeypatch, tmp_path, capsys):
    monkeypatch.setattr(limits, "physical_memory", lambda: 2**30)
    code = swarm_run.main([str(SMALL), "-O", "run.duration=1e7", "--record", str(tmp_path / "r.npz")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "would take" in err and "Traceback" not in err
    assert not (tmp_path / "r.npz").exists()


def test_the_recorder_grows_as_the_episode_runs(write_mission):
    """An episode of 10^6 s at dt 0.01 that ends at its first step: the recorder used to reserve 10^8 frames
    (8 GB) up front and fail at once under the sandbox's 3 GB of address space."""
    tree = one_agent_mission(spawn={"x": [0, 0], "y": [0, 0], "z": [0.5, 0.5]})
    tree["run"].update(dt=0.01, duration=1e6, end_conditions=["time_limit", "team_eliminated"])
    tree["interactions"] = [{"plugin": "ground_collision"}]
    path = write_mission(tree)

    def body():
        limits.physical_memory = lambda: 64 * 2**30  # the recording's worst case passes the check
        result = Simulator(path).run(record=True)
        return "ok", f"{result.steps} {len(result.replay['t'])}"

    outcome, text = run_sandboxed(body, timeout_s=60)
    assert (outcome, text) == ("ok", "1 2")


def test_agents_at_one_point_step_in_linear_time():
    """80,000 agents at one point took 36 s for their first step: every neighbour query scanned them all."""
    sim = Simulator(SMALL, ["entities.0.count=80000", "entities.0.min_spacing=0", "run.duration=0.1",
                            "entities.0.spawn.x=[0,0]", "entities.0.spawn.y=[0,0]", "entities.0.spawn.z=[100,100]",
                            "entities.0.autonomy.plugin=external"])
    started = time.perf_counter()
    sim.run()
    assert time.perf_counter() - started < 10


def crowded(count: int) -> Simulator:
    # A flat 100 m x 100 m box fits at most 561 agents 5 m apart by area; random draws fill far fewer.
    return Simulator(SMALL, [f"entities.0.count={count}", "entities.0.min_spacing=5", "run.duration=0.1",
                             "entities.0.spawn.x=[-350,-250]", "entities.0.spawn.y=[-50,50]", "entities.0.spawn.z=[100,100]"])


def test_spawns_closer_than_min_spacing_are_reported():
    with pytest.warns(UserWarning, match=r"entity group blue\.0: \d+ of 500 agents spawned closer than min_spacing 5 m"):
        crowded(500).run(seed=3)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        crowded(50).run(seed=3)
