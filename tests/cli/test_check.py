"""`swarm-run --check` (issue #32 §9): what a mission's optimize section trains, block by block with sizes,
and a warning for a team that has no agents."""

import subprocess
import sys
from pathlib import Path

from swarm_evolve.layout import mission_layout
from swarm_evolve.sim import Simulator

ROOT = Path(__file__).resolve().parents[2]
TUNED = str(ROOT / "tests" / "layout" / "missions" / "tuned.yaml")
SWARM_RUN = str(Path(sys.executable).with_name("swarm-run"))


def check(*args: str) -> list[str]:
    done = subprocess.run([SWARM_RUN, *args, "--check"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    return done.stdout.splitlines()


def test_check_prints_the_blocks_an_optimize_section_trains():
    layout = mission_layout(Simulator(TUNED))
    line = next(line for line in check(TUNED) if line.startswith("optimize:"))
    assert line == f"optimize: trains {layout.describe()}, {layout.size} parameters in all, fitness of team blue"
    assert "attack@0[851] + attack@1[851] + gains[2]" in line  # the per-group copies and the gains


def test_a_mission_without_an_optimize_section_prints_none():
    assert not [line for line in check("base_attack_small") if line.startswith("optimize:")]


def test_check_warns_about_a_team_with_no_agents():
    lines = check(TUNED, "-O", "entities.2.count=0")  # red's only group
    assert "warning: team red has no agents: no entity group of it has a count above 0" in lines
    assert lines[-1] == "ok: 1 warning(s)"
    assert check(TUNED)[-1] == "ok: 0 warning(s)"
