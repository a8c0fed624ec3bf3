"""One test per class of hostile mission input in issue #18: each ends in one MissionError line naming the
file, the line and the key where there is one, or loads when the file is valid."""

import dataclasses
import re
import time

import pytest

import swarm_evolve
from swarm_evolve.mission import limits
from swarm_evolve.sim import Simulator
from tests.conftest import MISSIONS

YAML = (MISSIONS / "base_attack_small.yaml").read_text()
XML = (MISSIONS / "base_attack_small.xml").read_text()
XML_BODY = re.sub(r"^<\?xml[^>]*\?>", "", XML)


def write(tmp_path, name: str, data) -> str:
    path = tmp_path / name
    path.write_bytes(data if isinstance(data, bytes) else data.encode())
    return str(path)


def error(path, overrides=None) -> str:
    with pytest.raises(swarm_evolve.MissionError) as info:
        swarm_evolve.load_mission(path, overrides)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path))
    return message


def test_xml_in_iso_8859_1_and_utf_16_loads(tmp_path):
    latin = write(tmp_path, "l.xml", ('<?xml version="1.0" encoding="ISO-8859-1"?><!-- caf\xe9 -->' + XML_BODY).encode("latin-1"))
    utf16 = write(tmp_path, "u.xml", ('<?xml version="1.0" encoding="UTF-16"?>' + XML_BODY).encode("utf-16"))
    specs = [dataclasses.replace(swarm_evolve.load_mission(p), source="") for p in (latin, utf16, MISSIONS / "base_attack_small.xml")]
    assert specs[0] == specs[1] == specs[2]


def test_bytes_that_are_not_utf_8_name_their_line(tmp_path):
    assert "m.yaml:2: byte 0xff at offset" in error(write(tmp_path, "m.yaml", YAML.encode().replace(b"\n", b"\n\xff", 1)))
    assert re.search(r"x\.xml:\d+: malformed XML", error(write(tmp_path, "x.xml", XML.encode() + b"\xff")))


def test_deep_nesting_is_refused_at_once(tmp_path):
    started = time.perf_counter()
    assert "nested more than 32 levels" in error(write(tmp_path, "d.yaml", "a: " + "[" * 1000 + "]" * 1000))
    assert "nested more than 32 levels" in error(write(tmp_path, "d.xml", "<mission>" + "<a>" * 100_000 + "</a>" * 100_000 + "</mission>"))
    assert time.perf_counter() - started < 5


def test_an_alias_bomb_does_not_expand(tmp_path):
    levels = ['a0: &a0 ["x","x","x","x","x","x","x","x","x"]']
    levels += [f"a{k}: &a{k} [{','.join([f'*a{k - 1}'] * 9)}]" for k in range(1, 12)]  # 9^12 leaves
    started = time.perf_counter()
    assert "a0: unknown key" in error(write(tmp_path, "b.yaml", "\n".join(levels) + "\n" + YAML))
    assert time.perf_counter() - started < 5


def test_huge_integers_and_layers_name_their_key(tmp_path):
    assert "entities[0].count: value 400-digit integer is out of range" in error(
        write(tmp_path, "h.xml", XML.replace('count="10"', f'count="{"9" * 400}"', 1)))
    assert "entities[0].count: value 400-digit integer is out of range" in error(
        write(tmp_path, "h.yaml", YAML.replace("count: 10", "count: " + "9" * 400, 1)))
    assert "entities[0].count: wrong type; expected an integer" in error(write(tmp_path, "i.yaml", YAML.replace("count: 10", "count: " + "9" * 5000, 1)))
    assert "policies[0].layers: 2.28e+11 parameters" in error(
        write(tmp_path, "l.xml", re.sub(r'layers="[^"]*"', 'layers="102 2147483648 3"', XML)))


def test_os_errors_are_one_line(tmp_path):
    assert error("/dev/null").endswith("not a regular file; expected a mission file")
    assert error(str(tmp_path)).endswith("not a regular file; expected a mission file")
    assert error(str(tmp_path / "none.yaml")).endswith("mission file not found")


def test_a_step_count_past_int_max_is_refused():
    message = error(MISSIONS / "base_attack_small.yaml", ["run.dt=0.001", "run.duration=1e7"])
    assert "run.duration: 1e+07 s at dt 0.001 s is 1e+10 steps; expected at most 2147483647 steps" in message


@pytest.mark.parametrize("override", ["entities.0.spawn.x=[-1e308,1e308]", "teams.0.base=[0,0,-1e308]",
                                      "entities.0.autonomy.plugin=waypoints"])
def test_positions_have_a_range(override):
    if "waypoints" in override:
        message = error(MISSIONS / "base_attack_small.yaml", [override, "entities.0.autonomy.points=[[0,0,1e9]]"])
    else:
        message = error(MISSIONS / "base_attack_small.yaml", [override])
    assert "is out of range; expected a value in [-1e+06, 1e+06]" in message


def test_engine_limits_are_checked_at_their_key(tmp_path):
    mission = MISSIONS / "base_attack_small.yaml"
    assert "policies[0].layers: policy 'attack' has layers 101-200-200-50-3: its input must be 102" in error(
        mission, ["policies.0.layers=[101,200,200,50,3]"])
    assert "entities[0].autonomy.points: no waypoints" in error(
        mission, ["entities.0.autonomy.plugin=waypoints", "entities.0.autonomy.mode=points", "entities.0.autonomy.points=[]"])
    teams = "".join(f"- name: {name}\n  base: [0, 0, 0]\n" for name in ["blue", "red"] + [f"t{i}" for i in range(63)])
    many = write(tmp_path, "t.yaml", re.sub(r"teams:\n(.*\n)*?policies:", "teams:\n" + teams + "policies:", YAML))
    assert re.search(r"t\.yaml:\d+: teams: 65 teams; expected at most 64 teams", error(many))


def test_memory_that_cannot_fit_names_the_key_and_the_need(monkeypatch):
    monkeypatch.setattr(limits, "physical_memory", lambda: 2**30)
    message = error(MISSIONS / "base_attack_small.yaml", ["entities.0.count=100000"])
    assert "entities[0].count: the mission needs about 1.7 GiB of memory" in message
    assert "expected at most this machine's 1.0 GiB" in message


def test_control_bytes_in_yaml_give_one_line_with_its_number(tmp_path):
    assert "c.yaml:10: character #x0001 is not allowed in YAML" in error(write(tmp_path, "c.yaml", YAML.replace("name: blue", "name: bl\x01ue")))


@pytest.mark.parametrize("text", ["\u0661\u0660", "1_0", "0x10", "1:30"])
def test_only_ascii_decimal_numbers_are_numbers(tmp_path, text):
    assert "entities[0].count: wrong type" in error(write(tmp_path, "n.xml", XML.replace('count="10"', f'count="{text}"', 1)))
    assert "entities[0].count: wrong type" in error(write(tmp_path, "n.yaml", YAML.replace("count: 10", f"count: {text}", 1)))


@pytest.mark.parametrize("spelling", ["1e-1", "1E-1", "0.1", ".1", "+1e-1", "10e-2"])
def test_every_ordinary_float_spelling_is_a_float(tmp_path, spelling):
    in_file = swarm_evolve.load_mission(write(tmp_path, "f.yaml", YAML.replace("dt: 0.1", f"dt: {spelling}", 1)))
    overridden = swarm_evolve.load_mission(MISSIONS / "base_attack_small.yaml", [f"run.dt={spelling}"])
    assert in_file.run.dt == overridden.run.dt == pytest.approx(0.1)
    assert swarm_evolve.load_mission(MISSIONS / "base_attack_small.yaml", ["run.dt=1e-6"]).run.dt == 1e-6


def test_one_hundred_thousand_agents_spawn_in_seconds():
    mission = swarm_evolve.load_mission(MISSIONS / "base_attack_small.yaml",
                                 ["entities.0.count=100000", "run.duration=0.1", "entities.0.spawn.x=[-20000,20000]",
                                  "entities.0.spawn.y=[-20000,20000]",
                                  # no network to run; `external` still uses the policy block (checks.py)
                                  "entities.0.autonomy.plugin=external"])
    started = time.perf_counter()
    Simulator(mission).run()
    assert time.perf_counter() - started < 10
