"""The mission inputs of issue #33 §6 and §7 that ended in a traceback or a silently wrong mission: each now
gives one MissionError line naming the file (and line or key), or loads as written."""

import re

import pytest

import swarm_evolve
from tests.conftest import MISSIONS
from tests.mission.test_hostile import XML, XML_BODY, YAML, error, write

SPAWN = "  spawn:\n    x: [-350, -250]\n    y: [-200, 200]\n    z: [80, 120]\n"


@pytest.mark.parametrize("encoding", ["EBCDIC-NOPE", "x-unknown", "UTF-32"])
def test_an_unusable_xml_encoding_is_one_line(tmp_path, encoding):
    path = write(tmp_path, "e.xml", f'<?xml version="1.0" encoding="{encoding}"?>' + XML_BODY)
    message = error(path)
    assert re.match(re.escape(path) + r":1: (unusable XML encoding|malformed XML)", message), message


def test_a_lone_surrogate_in_a_name_is_refused_in_the_file_and_through_an_override(tmp_path):
    message = error(write(tmp_path, "s.yaml", YAML.replace("name: base_attack_small", 'name: "m\\ud800"', 1)))
    assert "s.yaml:3: name: a lone surrogate; expected text of whole characters, got str '" in message
    message = error(MISSIONS / "base_attack_small.yaml", ["policies.0.name=a\udcff"])
    assert "override -O policies.0.name=a\\udcff: policies[0].name: a lone surrogate" in message
    message.encode("utf-8")  # the message itself can be printed and logged


def test_a_401_digit_layer_size_names_its_key(tmp_path):
    message = error(write(tmp_path, "l.xml", re.sub(r'layers="[^"]*"', f'layers="102 {"9" * 401} 3"', XML)))
    assert "policies[0].layers: layer size 401-digit integer is out of range; expected sizes up to" in message


def test_a_teams_element_before_team_elements_is_one_line(tmp_path):
    path = write(tmp_path, "t.xml", XML.replace("<team ", "<teams/><team ", 1))
    assert re.search(r"t\.xml:7: <team> after a <teams> element", error(path))


def test_a_file_name_over_255_bytes_is_one_line(tmp_path):
    assert error(str(tmp_path / ("m" * 300 + ".yaml"))).endswith("File name too long")


def test_an_override_through_an_alias_changes_only_the_place_it_names(tmp_path):
    aliased = YAML.replace(SPAWN, "  spawn: &box\n    x: [-350, -250]\n    y: [-200, 200]\n    z: [80, 120]\n", 1)
    aliased = aliased.replace("  spawn:\n    x: [250, 350]\n    y: [-100, 100]\n    z: [40, 120]\n", "  spawn: *box\n", 1)
    path = write(tmp_path, "a.yaml", aliased)
    plain = swarm_evolve.load_mission(path)
    assert plain.entities[1].spawn == plain.entities[0].spawn  # the alias is read as written
    moved = swarm_evolve.load_mission(path, ["entities.0.spawn.x=[-300,-200]"])
    assert moved.entities[0].spawn.x == (-300, -200)
    assert moved.entities[1].spawn == plain.entities[1].spawn
    again = swarm_evolve.load_mission(path, ["entities.1.spawn.z=[50,60]"])
    assert again.entities[1].spawn.z == (50, 60) and again.entities[0].spawn == plain.entities[0].spawn
