"""The env's viewing conventions (issue #32 §8): render_mode="human" opens a live window where a display
exists and is one clear error where none does; render() without a render mode warns and returns None, as
Gymnasium's envs do; `agent_hz` makes one env step span several engine steps, as PyFlyt's does."""

import os
import shutil
import subprocess
import sys
import time

import numpy as np
import pytest

from swarm_evolve.env import ParallelEnv


def test_render_without_a_render_mode_warns_and_returns_none():
    env = ParallelEnv("base_attack_small")
    env.reset(seed=1)
    with pytest.warns(UserWarning, match="without a render mode"):
        assert env.render() is None


def test_human_without_a_display_is_one_line(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    if not sys.platform.startswith("linux"):
        pytest.skip("the display check is Linux's")
    with pytest.raises(ValueError, match="render_mode='human' needs a display, and neither DISPLAY nor "
                                         "WAYLAND_DISPLAY is set") as error:
        ParallelEnv("base_attack_small", render_mode="human")
    assert "\n" not in str(error.value)


WINDOW_SCRIPT = """
import matplotlib.pyplot as plt
from swarm_evolve.env import ParallelEnv
env = ParallelEnv("base_attack_small", render_mode="human", render_size=(320, 240), overrides=["run.duration=1"])
env.reset(seed=1)
while env.agents:
    assert env.step({a: [0.0, 0.0, 1.0] for a in env.agents})[0] is not None
figure = plt.gcf()
print(plt.get_backend(), figure.get_label(), figure.axes[0].images[0].get_array().shape)
env.close()
print(len(plt.get_fignums()))
"""


@pytest.mark.skipif(not shutil.which("Xvfb"), reason="needs Xvfb for a display to open the window on")
def test_human_opens_a_live_window_on_a_display(tmp_path):
    display = ":97"
    server = subprocess.Popen(["Xvfb", display, "-screen", "0", "800x600x24"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    try:
        time.sleep(1.0)
        environ = {k: v for k, v in os.environ.items() if k not in ("MPLBACKEND", "WAYLAND_DISPLAY")}
        out = subprocess.run([sys.executable, "-c", WINDOW_SCRIPT], env={**environ, "DISPLAY": display}, cwd=tmp_path,
                             capture_output=True, text=True, timeout=120)
    finally:
        server.terminate()
        server.wait(timeout=10)
    assert out.returncode == 0, out.stderr
    backend_line, closed = out.stdout.strip().splitlines()
    assert backend_line.split()[1:] == ["base_attack_small", "(240,", "320,", "3)"]  # the env's frames, drawn
    assert backend_line.split()[0].lower() not in ("agg", "template") and closed == "0"


def test_agent_hz_repeats_the_action_over_engine_steps():
    fine = ParallelEnv("base_attack_small", overrides=["run.duration=6"])
    coarse = ParallelEnv("base_attack_small", overrides=["run.duration=6"], agent_hz=2.5)  # 10 Hz engine: 4 steps
    assert coarse.metadata["render_fps"] == 2.5 and fine.metadata["render_fps"] == 10
    fine.reset(seed=4)
    coarse.reset(seed=4)
    rng = np.random.default_rng(0)
    steps = 0
    while coarse.agents:
        actions = {a: rng.uniform(-1, 1, 3) for a in coarse.agents}
        obs, rewards, terminations, truncations, infos = coarse.step(actions)
        summed = dict.fromkeys(rewards, 0.0)
        kills = dict.fromkeys(rewards, 0)
        for _ in range(4):
            if not fine.agents:
                break
            fine_obs, fine_rewards, *_, fine_infos = fine.step({a: actions[a] for a in fine.agents})
            for a, r in fine_rewards.items():
                summed[a] += r
                kills[a] += fine_infos[a]["kills"]
        steps += 1
        assert coarse.episode.steps == fine.episode.steps
        assert coarse.episode.pos.tobytes() == fine.episode.pos.tobytes()
        assert all(obs[a].tobytes() == fine_obs[a].tobytes() for a in obs)
        np.testing.assert_allclose([rewards[a] for a in rewards], [summed[a] for a in rewards], rtol=0, atol=1e-9)
        assert all(infos[a]["kills"] == kills[a] for a in infos)
    assert steps == 15 and not fine.agents and all(truncations.values())


@pytest.mark.parametrize("agent_hz", [3, 0, -5, 20, float("nan"), "5", True])
def test_agent_hz_must_divide_the_engine_rate(agent_hz):
    with pytest.raises(ValueError, match=r"agent_hz must divide the engine's rate of 10 Hz \(run.dt 0.1 s\) into a "
                                         r"whole number of engine steps, got .*; for example 10, 5, 2, 1"):
        ParallelEnv("base_attack_small", agent_hz=agent_hz)
