"""Every shipped mission parses in both syntaxes, and the XML and YAML twins are the same mission."""

import dataclasses

import numpy as np
import pytest

import swarm_evolve
from tests.conftest import MISSIONS

XML_FILES = sorted(MISSIONS.glob("*.xml"))


def test_every_mission_has_both_syntaxes():
    yaml_stems = {p.stem for p in MISSIONS.glob("*.yaml")}
    assert XML_FILES, "no missions found"
    assert {p.stem for p in XML_FILES} == yaml_stems
    for required in ("base_attack", "base_attack_simple", "base_attack_small", "team_match", "team_match_small"):
        assert required in yaml_stems


@pytest.mark.parametrize("xml_path", XML_FILES, ids=lambda p: p.stem)
def test_twins_give_the_same_spec(xml_path):
    from_xml = swarm_evolve.load_mission(xml_path)
    from_yaml = swarm_evolve.load_mission(xml_path.with_suffix(".yaml"))
    assert dataclasses.replace(from_xml, source="") == dataclasses.replace(from_yaml, source="")
    assert from_xml.name == xml_path.stem


@pytest.mark.parametrize("xml_path", XML_FILES, ids=lambda p: p.stem)
def test_twins_give_identical_episodes(xml_path):
    a = swarm_evolve.Simulator(xml_path).run(seed=11, record=True)
    b = swarm_evolve.Simulator(xml_path.with_suffix(".yaml")).run(seed=11, record=True)
    assert a.teams == b.teams and a.steps == b.steps
    for key in ("pos", "vel", "att", "alive"):
        assert np.array_equal(a.replay[key], b.replay[key])


def test_paper_sizes_of_base_attack():
    spec = swarm_evolve.load_mission(MISSIONS / "base_attack.xml")
    assert spec.run.dt == 0.1 and spec.run.duration == 200
    counts = {e.team: e.count for e in spec.entities}
    assert counts == {"blue": 50, "red": 20}
    red = next(t for t in spec.teams if t.name == "red")
    assert red.base == (1000.0, 0.0, 0.0) and red.base_radius == 25.0


def test_defaults_are_filled_from_the_registry():
    spec = swarm_evolve.load_mission(MISSIONS / "base_attack_small.yaml")
    blue = spec.entities[0]
    assert blue.motion.params["max_thrust"] == 50.0 and blue.motion.params["max_h_lambda"] == 1.0
    assert spec.score.name == "combat_score" and spec.score.params["kill"] == 10.0


def test_controller_defaults_to_the_motion_models_own(write_mission):
    from tests.conftest import one_agent_mission

    spec = swarm_evolve.load_mission(write_mission(one_agent_mission()))
    assert spec.entities[0].controller.name == "simple_aircraft_pid"


def test_overrides_change_values_by_name_and_index():
    spec = swarm_evolve.load_mission(MISSIONS / "base_attack_small.xml",
                              ["run.duration=30", "teams.red.base_radius=40", "entities.blue.count=3",
                               "entities.1.motion.max_rotor=1100", "score.kill=5"])
    assert spec.run.duration == 30.0
    assert next(t for t in spec.teams if t.name == "red").base_radius == 40.0
    assert spec.entities[0].count == 3
    assert spec.entities[1].motion.params["max_rotor"] == 1100.0
    assert spec.score.params["kill"] == 5.0
    assert swarm_evolve.load_mission(MISSIONS / "base_attack_small.xml", {"run.seed": 9}).run.seed == 9


@pytest.mark.parametrize("xml_path", XML_FILES, ids=lambda p: p.stem)
def test_dumped_mission_loads_to_the_same_spec(xml_path, tmp_path):
    from swarm_evolve.mission.dump import dump_yaml

    spec = swarm_evolve.load_mission(xml_path, ["run.duration=12"])
    path = tmp_path / "resolved.yaml"
    path.write_text(dump_yaml(spec))
    assert dataclasses.replace(swarm_evolve.load_mission(path), source="") == dataclasses.replace(spec, source="")
