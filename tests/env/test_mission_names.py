"""Python takes the packaged mission names the CLIs take (issue #32 §3), from any working folder: a pip user
has no missions/ folder beside them."""

import subprocess
import sys

import pytest

from swarm_evolve.errors import MissionError
from swarm_evolve.sim import Simulator

SCRIPT = """
import swarm_evolve
from swarm_evolve.env import ParallelEnv
sim = swarm_evolve.Simulator("base_attack_small")
env = ParallelEnv("team_match_small.yaml", overrides=["run.duration=2"])
print(sim.mission.name, sim.run(seed=1).steps, env.simulator.mission.name, len(env.reset(seed=1)[0]))
"""


def test_packaged_names_work_from_outside_the_repository(tmp_path):
    out = subprocess.run([sys.executable, "-c", SCRIPT], cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["base_attack_small", "600", "team_match_small", "10"]


@pytest.mark.parametrize("name, hint", [("base_atack_small", "did you mean 'base_attack_small'?"),
                                        ("team_match_smal.yaml", "did you mean 'team_match_small'?"),
                                        ("zzz", "packaged: base_attack,")])
def test_an_unknown_name_is_one_line_with_the_nearest(name, hint, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(MissionError) as error:
        Simulator(name)
    message = str(error.value)
    assert message.startswith(f"{name}: mission not found, neither a file nor a packaged mission's name (")
    assert hint in message
    assert "\n" not in message


def test_a_file_in_the_working_folder_wins_over_a_packaged_name(tmp_path, monkeypatch):
    from tests.conftest import MISSIONS

    text = (MISSIONS / "base_attack_small.yaml").read_text().replace("name: base_attack_small", "name: mine")
    (tmp_path / "base_attack_small.yaml").write_text(text)
    monkeypatch.chdir(tmp_path)
    assert Simulator("base_attack_small.yaml").mission.name == "mine"
