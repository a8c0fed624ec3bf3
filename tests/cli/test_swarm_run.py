"""swarm-run through its real console script: output formats, replays and exit codes."""

import json
import shutil
import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import MISSIONS

SMALL = str(MISSIONS / "base_attack_small.xml")


def swarm_run(*args):
    exe = shutil.which("swarm-run") or str(__import__("pathlib").Path(sys.executable).with_name("swarm-run"))
    return subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)


def test_summary_by_default():
    out = swarm_run(SMALL)
    assert out.returncode == 0, out.stderr
    assert "mission base_attack_small" in out.stdout
    assert out.stdout.splitlines()[1].split()[:4] == ["team", "score", "kills", "losses"]
    assert any(line.startswith("blue") for line in out.stdout.splitlines())


def test_json_output_and_seed():
    out = swarm_run(SMALL, "--json", "--seed", "3")
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout)
    assert set(result) == {"mission", "seed", "steps", "sim_time", "wall_time", "teams", "groups"}
    assert set(result["groups"]) == {"blue.0", "red.0"}
    assert result["seed"] == 3 and result["mission"] == "base_attack_small"
    assert set(result["teams"]) == {"blue", "red"}
    assert set(result["teams"]["blue"]) >= {"score", "kills", "losses", "base_hits", "ground_collisions",
                                            "midair_collisions", "shots", "hits", "survivors"}


def test_overrides_apply():
    out = swarm_run(SMALL, "--json", "-O", "run.duration=5", "-O", "entities.blue.count=2")
    result = json.loads(out.stdout)
    assert result["steps"] == 50
    assert result["teams"]["blue"]["survivors"] + result["teams"]["blue"]["losses"] == 2


def test_record_writes_the_replay(tmp_path):
    path = tmp_path / "r.npz"
    out = swarm_run(SMALL, "--record", str(path), "-O", "run.duration=5")
    assert out.returncode == 0, out.stderr
    with np.load(path, allow_pickle=False) as replay:
        t, n = replay["t"].shape[0], replay["team"].shape[0]
        assert t == 51 and n == 14
        assert replay["pos"].shape == (t, n, 3) and replay["att"].shape == (t, n, 3)
        assert replay["alive"].dtype == bool and replay["alive"].shape == (t, n)
        assert set(replay["kind"]) == {"fixed_wing_6dof", "quadrotor"}
        for key in ("shot_t", "kill_t", "collision_t", "base_hit_t", "team_names", "team_base"):
            assert key in replay
    from swarm_evolve import viz

    viz.load_replay(path)  # the engine's replay passes the viewer's format check


def test_list_plugins_shows_tables():
    out = swarm_run("--list-plugins")
    assert out.returncode == 0
    assert "simple_aircraft (pairs with simple_aircraft_pid)" in out.stdout
    assert "max_speed: float = 40.0 m/s [0, 1000]" in out.stdout
    assert "mode: choice = 'points' one of points, enemy_base" in out.stdout


@pytest.mark.parametrize("args, fragment", [
    ((str(MISSIONS / "missing.xml"),), "mission file not found"),
    ((SMALL, "-O", "run.dt=oops"), "run.dt: wrong type"),
    ((SMALL, "-O", "teams.nobody.base_radius=1"), "no entry named 'nobody'"),
    ((SMALL, "--seed", "-1"), "--seed must be in"),
    ((), "no mission file given"),
])
def test_user_errors_exit_2_with_one_line(args, fragment):
    out = swarm_run(*args)
    assert out.returncode == 2
    assert fragment in out.stderr and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1


def test_argparse_errors_exit_2():
    assert swarm_run(SMALL, "--bogus").returncode == 2


def test_render_shortcut_draws_the_episode(tmp_path):
    from PIL import Image

    gif = tmp_path / "run.gif"
    out = swarm_run(SMALL, "-O", "run.duration=3", "--render", str(gif))
    assert out.returncode == 0, out.stderr
    with Image.open(gif) as image:
        assert image.n_frames == 31  # the initial state and 30 steps
    bad = swarm_run(SMALL, "-O", "run.duration=1", "--render", str(tmp_path / "run.avi"))
    assert bad.returncode == 2 and "Traceback" not in bad.stderr and ".avi" in bad.stderr
