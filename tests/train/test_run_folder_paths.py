"""Every path the trainer writes stays inside the run folder, whatever a team's name says (issue #33): a
side's folder is one plain name inside the run folder, and links out of it are refused."""

import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from swarm_evolve.train import TrainConfig
from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.coevolve import CoevolveConfig, Coevolver

TWO_TEAMS = Path(__file__).parents[1] / "evaluate" / "missions" / "two_policies.yaml"


@pytest.mark.parametrize("name, why", [
    ("../x", "holds '/'"), ("../../x", "holds '/'"), ("/abs/path", "holds '/'"), ("blue/", "holds '/'"),
    ("a\\b", "holds '\\\\'"), ("a\0b", "holds '\\x00'"), ("..", "no folder name"), (".", "no folder name"),
    ("", "no folder name"),
])
def test_a_side_folder_is_one_plain_name_inside_the_run_folder(tmp_path, name, why):
    with pytest.raises(rf.RunFolderError, match="cannot name its folder inside the run folder") as error:
        rf.side_folder(tmp_path / "run", name)
    assert why in str(error.value)


def test_a_side_folder_that_links_out_is_refused(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    assert rf.side_folder(run, "blue") == run / "blue"
    (tmp_path / "elsewhere").mkdir()
    (run / "red").symlink_to(tmp_path / "elsewhere")
    with pytest.raises(rf.RunFolderError, match="lies outside the run folder"):
        rf.side_folder(run, "red")


def escaping_mission(tmp_path: Path, team: str) -> Path:
    mission = yaml.safe_load(TWO_TEAMS.read_text())
    mission["teams"][1]["name"] = mission["entities"][1]["team"] = team
    path = tmp_path / "escape.yaml"
    path.write_text(yaml.safe_dump(mission))
    return path


def written(folder: Path) -> set[str]:
    return {str(p.relative_to(folder)) for p in folder.rglob("*")}


@pytest.mark.parametrize("team", ["../x", "blue/"])
def test_a_team_named_out_of_the_run_folder_writes_nothing(tmp_path, team):
    """However the name arrives (the mission reader may refuse it first): one line, exit 2, and nothing is
    written outside the run folder, nor into another team's folder."""
    mission = escaping_mission(tmp_path, team)
    before = written(tmp_path)
    exe = Path(sys.executable).with_name("swarm-evolve")
    done = subprocess.run([str(exe), str(mission), "--coevolve", "--out", str(tmp_path / "run"), "--iterations",
                           "1", "--population", "4", "--quiet"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "Traceback" not in done.stderr, done.stderr
    assert len(done.stderr.strip().splitlines()) == 1 and team in done.stderr, done.stderr
    assert written(tmp_path) == before  # not even the run folder


def test_the_trainer_refuses_the_name_past_the_mission_check(tmp_path, monkeypatch):
    """The mission reader is bypassed: the trainer itself refuses, before writing anything."""
    from swarm_evolve.train import coevolve

    real = coevolve.coevolve_teams
    monkeypatch.setattr(coevolve, "coevolve_teams",
                        lambda sim, config: [("../x" if t == "red" else t, info) for t, info in real(sim, config)])
    out = tmp_path / "run"
    with pytest.raises(rf.RunFolderError, match=r"team '\.\./x' cannot name its folder"):
        Coevolver(CoevolveConfig(TrainConfig(mission=str(TWO_TEAMS), out=str(out), population=4)))
    assert not out.exists() and not (tmp_path / "x").exists()
