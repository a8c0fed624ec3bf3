"""The package as a user installs it: missions inside it and found by bare name, `--version` on every
command, and a real episode exported for Tacview with attitudes that fly the way the aircraft turn."""

import importlib.metadata
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve.mission.catalog import missions_dir, packaged_missions
from tests.conftest import MISSIONS
from tests.viz.acmi_reader import read_acmi


def command(name, *args, cwd=None):
    exe = Path(sys.executable).with_name(name)
    return subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, timeout=300, cwd=cwd)


def test_the_package_ships_every_mission_of_the_missions_folder():
    sources = sorted(p.name for p in MISSIONS.iterdir() if p.suffix in (".xml", ".yaml"))
    assert sorted(p.name for paths in packaged_missions().values() for p in paths) == sources
    installed = Path(swarm_evolve.__file__).resolve().parent / "missions"
    if installed.is_dir():  # an installed package: its copies are the missions/ files, byte for byte
        assert missions_dir() == installed
        for name in sources:
            assert (installed / name).read_bytes() == (MISSIONS / name).read_bytes(), name


def test_list_missions_names_them_all(tmp_path):
    done = command("swarm-run", "--list-missions", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    listed = [line.split()[0] for line in done.stdout.splitlines()[1:]]
    assert listed == sorted({p.stem for p in MISSIONS.iterdir() if p.suffix in (".xml", ".yaml")})


@pytest.mark.parametrize("name", ["base_attack_small", "base_attack_small.yaml"])
def test_a_bare_name_runs_the_packaged_mission_from_any_folder(tmp_path, name):
    done = command("swarm-run", name, "-O", "run.duration=2", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert "mission base_attack_small" in done.stdout


def test_a_path_still_wins_and_a_missing_name_is_one_error_line(tmp_path):
    local = tmp_path / "base_attack_small.xml"
    local.write_text((MISSIONS / "base_attack_small.xml").read_text().replace('name="base_attack_small"',
                                                                              'name="local_copy"'))
    done = command("swarm-run", "base_attack_small.xml", "-O", "run.duration=2", cwd=tmp_path)
    assert done.returncode == 0 and "mission local_copy" in done.stdout, done.stderr
    missing = command("swarm-run", "no_such_mission", cwd=tmp_path)
    assert missing.returncode == 2 and "not found" in missing.stderr
    assert len(missing.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("name", ["swarm-run", "swarm-evolve", "swarm-replay", "swarm-match"])
def test_version_on_every_command(name):
    done = command(name, "--version")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[:2] == [name, importlib.metadata.version("swarm-evolve")]
    line = " ".join(done.stdout.split())  # argparse wraps the version text at the terminal's width
    assert "(distribution swarm-evolve, import package swarm_evolve, built from commit " in line
    assert swarm_evolve.__version__ == importlib.metadata.version("swarm-evolve")


def test_the_distribution_installs_one_package_named_apart_from_pypis_swarm():
    """PyPI's `swarm` is an unrelated game: this project must not install a top-level `swarm`."""
    files = importlib.metadata.distribution("swarm-evolve").files
    top = {f.parts[0] for f in files if f.parts[0] != ".." and not f.parts[0].endswith(".dist-info")}
    assert top == {"swarm_evolve"}


@pytest.mark.parametrize("args, usage", [(["train", "--help"], "usage: swarm-evolve [train] "),
                                         (["plot", "--help"], "usage: swarm-evolve plot "),
                                         (["--help"], "usage: swarm-evolve [train] MISSION")])
def test_each_subcommand_help_shows_how_to_call_it(args, usage):
    done = command("swarm-evolve", *args)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith(usage), done.stdout.splitlines()[0]


# simple_aircraft turns exactly as it banks (yaw' = V/L tan(roll)); the 6-DoF model also while it rolls
# into and out of a turn, so there the signs agree mostly. A flipped roll would agree about 1 - that often.
@pytest.mark.parametrize("mission, agreement", [("base_attack_simple", 0.99), ("base_attack_small", 0.65)])
def test_an_episode_exported_for_tacview_turns_the_way_it_banks(tmp_path, mission, agreement):
    """Tacview: roll positive = right wing down, yaw clockwise from north. A right turn (right wing down)
    turns clockwise, so across a real episode of fixed-wing agents, Tacview's roll and the rate of its yaw
    have the same sign; and every kill and collision of the replay is a Destroyed event."""
    npz, acmi = tmp_path / "run.npz", tmp_path / "run.acmi"
    done = command("swarm-run", MISSIONS / f"{mission}.xml", "--record", npz, "--render", acmi,
                   "-O", "run.duration=40")
    assert done.returncode == 0, done.stderr
    rec = read_acmi(acmi)
    agreeing = total = 0
    for obj in rec.objects.values():
        if obj.props["Type"] != "Air+FixedWing" or len(obj.track) < 3:
            continue
        t = np.array([time for time, _ in obj.track])
        yaw = np.unwrap(np.radians([v[5] for _, v in obj.track]))
        roll = np.array([v[3] for _, v in obj.track])
        rate = np.gradient(yaw, t)
        banked = (np.abs(roll) > 5) & (np.abs(rate) > math.radians(2))
        agreeing += int(np.sum(np.sign(roll[banked]) == np.sign(rate[banked])))
        total += int(banked.sum())
    assert total > 20 and agreeing / total > agreement, (agreeing, total)
    with np.load(npz) as replay:
        destroyed = len(replay["kill_t"]) + sum(1 if b < 0 else 2 for b in replay["collision_b"])
    assert sum(kind == "Destroyed" for _, kind, _, _ in rec.events) == destroyed
