"""Team and group names become file and folder names (issue #33 §1): a name that is not one plain path
segment is refused where the mission is read, with the file, line, key and the allowed characters."""

import pytest

import swarm_evolve
from swarm_evolve.mission.names import ALLOWED
from tests.conftest import MISSIONS
from tests.mission.test_hostile import XML, YAML, error, write


@pytest.mark.parametrize("name", ["../../x", "/abs/path", "blue/", "a/b", ".", "..", ".hidden", "-x", "a b",
                                  "caf\u00e9", "x" * 65, "bl\\ue"])
def test_a_team_name_that_is_not_a_file_name_is_refused_at_its_line(tmp_path, name):
    message = error(write(tmp_path, "t.xml", XML.replace('name="blue"', f'name="{name}"', 1).replace(
        'team="blue"', f'team="{name}"', 1).encode("utf-8", "surrogatepass")))
    assert "t.xml:7: teams[0].name: team name" in message and "cannot be a file name" in message
    assert message.endswith(f"expected {ALLOWED}")


def test_names_are_checked_in_yaml_and_through_overrides(tmp_path):
    message = error(write(tmp_path, "t.yaml", YAML.replace("- name: red", "- name: ../red", 1)))
    assert "t.yaml:14: teams[1].name: team name '../red' cannot be a file name" in message
    message = error(MISSIONS / "base_attack_small.yaml", ["teams.0.name=/tmp/x", "entities.0.team=/tmp/x"])
    assert "override -O teams.0.name=/tmp/x: teams[0].name: team name '/tmp/x' cannot be a file name" in message


def test_blue_and_blue_slash_cannot_both_exist(tmp_path):
    message = error(MISSIONS / "base_attack_small.yaml", ["teams.1.name=blue/", "entities.1.team=blue/"])
    assert "teams[1].name: team name 'blue/' cannot be a file name" in message


def test_team_names_differing_only_in_case_are_refused():
    message = error(MISSIONS / "base_attack_small.yaml", ["teams.1.name=Blue", "entities.1.team=Blue"])
    assert "teams[1].name: team names 'blue' and 'Blue' differ only in case" in message


def test_a_group_name_that_is_not_a_file_name_is_refused():
    message = error(MISSIONS / "base_attack_small.yaml", ["entities.0.name=../g"])
    assert "override -O entities.0.name=../g: entities[0].name: entity group name '../g' cannot be a file name" in message


def test_a_default_group_name_of_a_long_team_name_loads():
    spec = swarm_evolve.load_mission(MISSIONS / "base_attack_small.yaml", ["teams.0.name=" + "x" * 64,
                                                                        "entities.0.team=" + "x" * 64])
    assert spec.entities[0].name == "x" * 64 + ".0"


@pytest.mark.parametrize("name", ["blue", "Red_2", "team-a", "a.b", "_x", "9lives", "x" * 64])
def test_plain_names_load(name):
    spec = swarm_evolve.load_mission(MISSIONS / "base_attack_small.yaml",
                                     [f"teams.0.name={name}", f"entities.0.team={name}", f"entities.0.name={name}"])
    assert spec.teams[0].name == spec.entities[0].name == name
