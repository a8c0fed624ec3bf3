"""The mission's `optimize` section: XML and YAML twins, a faithful dump, and one located error for each
way it can be wrong."""

from pathlib import Path

import pytest

import swarm_evolve
from swarm_evolve.mission.dump import dump_yaml

TUNED = Path(__file__).parents[1] / "layout" / "missions" / "tuned"
YAML = TUNED.with_suffix(".yaml").read_text()
XML = TUNED.with_suffix(".xml").read_text()


def with_change(tmp_path, text: str, old: str, new: str, suffix: str) -> Path:
    assert old in text, old
    path = tmp_path / f"m{suffix}"
    path.write_text(text.replace(old, new, 1))
    return path


def line_of(path: Path, needle: str) -> int:
    """The line of `needle` within the optimize section (the mission above it may hold the same text)."""
    lines = path.read_text().splitlines()
    start = next(n for n, line in enumerate(lines) if "optimize" in line)
    return next(n for n, line in enumerate(lines[start:], start=start + 1) if needle in line)


def test_xml_and_yaml_twins_give_one_section():
    from_yaml = swarm_evolve.load_mission(TUNED.with_suffix(".yaml")).optimize
    from_xml = swarm_evolve.load_mission(TUNED.with_suffix(".xml")).optimize
    assert from_yaml == from_xml
    assert from_yaml.team == "blue" and from_yaml.weights[0].copies == "per_group"
    heading, altitude = from_yaml.gains
    assert heading.entities == (0, 1) and (heading.min, heading.max, heading.scale) == (0.05, 1.0, 0.2)
    assert altitude.entities == (2,) and (altitude.min, altitude.max, altitude.scale) == (0.0, 1000.0, 2.0)


def test_a_mission_without_the_section_has_none_and_its_dump_adds_none(tmp_path):
    spec = swarm_evolve.load_mission(Path(__file__).parents[2] / "missions" / "base_attack_small.yaml")
    assert spec.optimize is None and "optimize" not in dump_yaml(spec)


@pytest.mark.parametrize("team_line", ["  team: blue\n", ""])
def test_the_dump_reads_back_to_the_same_section(tmp_path, team_line):
    """With its team or without (the default: the only team flying the trained networks), as a run folder's
    mission.yaml must for the run to resume."""
    text = TUNED.with_suffix(".yaml").read_text()
    assert "  team: blue\n" in text.split("optimize:")[1]
    source = tmp_path / "tuned.yaml"
    source.write_text(text.split("optimize:")[0] + "optimize:" + text.split("optimize:")[1].replace("  team: blue\n", team_line, 1))
    spec = swarm_evolve.load_mission(source)
    assert spec.optimize.team == ("blue" if team_line else "")
    path = tmp_path / "dumped.yaml"
    path.write_text(dump_yaml(spec))
    assert swarm_evolve.load_mission(path).optimize == spec.optimize


YAML_ERRORS = [
    ("    scale: 2.0\n", "    scale: 2.0\n  blocks:\n  - name: gainz\n    algo: gass\n", "name: gainz",
     "optimize.blocks[0].name: the section trains no block 'gainz'; expected a weights entry's policy or 'gains': "
     "attack, gains (did you mean 'gains'?)"),
    ("    scale: 2.0\n", "    scale: 2.0\n  blocks:\n  - name: gains\n    algo: gass\n    weight_decay: 0.1\n",
     "weight_decay: 0.1",
     "optimize.blocks[0].weight_decay: gass has no option 'weight_decay'; expected one of beta, gamma, "
     "max_var_ratio, sigma_floor, lr_decay"),
    ("    scale: 2.0\n", "    scale: 2.0\n  blocks:\n  - name: gains\n    algo: sep_cma\n", "algo: sep_cma",
     "optimize.blocks[0].algo: 'sep_cma' is not allowed; expected one of es, cem, gass"),
    ("    copies: per_group", "    copies: per_rank", "copies: per_rank",
     "optimize.weights[0].copies: 'per_rank' is not allowed; expected one of shared, per_team, per_group, per_agent"),
    ("  - policy: attack", "  - policy: atack", "policy: atack",
     "optimize.weights[0].policy: no entity group runs policy 'atack'; expected a policy run by a neural group: "
     "attack (did you mean 'attack'?)"),
    ("    param: heading_kp", "    param: heading_band_deg", "param: heading_band_deg",
     "optimize.gains[0].param: parameter 'heading_band_deg' of controller plugin 'simple_aircraft_pid' is not "
     "tunable; expected a tunable parameter: heading_kp, heading_ki, heading_kd, altitude_kp"),
    ("    param: heading_kp", "    param: heading_kq", "param: heading_kq",
     "(did you mean 'heading_kp'?)"),
    ("    max: 1.0", "    max: 2000", "max: 2000",
     "optimize.gains[0].max: 2000 is outside the parameter's range; expected a value in [0, 1000]"),
    ("    min: 0.05", "    min: 0.3", "min: 0.3",
     "optimize.gains[0].min: the mission's value 0.25 of 'heading_kp' is outside [0.3, 1]"),
    ("  - entity: 2", "  - entity: 7", "entity: 7",
     "optimize.gains[1].entity: there is no entity group 7; expected an index below 3"),
    ("  - entity: 2", "  - team: red\n    entity: 2", "team: red",
     "optimize.gains[1]: names its entity groups twice or not at all; expected exactly one of 'team' or 'entity'"),
    ("    scale: 2.0", "    scale: 0", "scale: 0",
     "optimize.gains[1].scale: scale 0 is not positive; expected a number > 0"),
    ("  team: blue\n  weights:", "  team: green\n  weights:", "team: green",
     "optimize.team: unknown team 'green'; expected one of blue, red"),
    ("    slot: controller\n    param: altitude_gain", "    slot: safety\n    param: altitude_gain", "slot: safety",
     "optimize.gains[1].slot: entity group 2 has no safety plugin"),
    ("  - entity: 2", "  - entity: 1", "param: altitude_gain",
     "optimize.gains[1].param: parameter 'altitude_gain' of controller plugin 'simple_aircraft_pid' does not exist; "
     "expected a tunable parameter: heading_kp"),
    ("  weights:\n  - policy: attack\n    copies: per_group\n", "  weightz: []\n", "weightz",
     "optimize.weightz: unknown key; expected one of team, weights, gains, blocks, behaviour (did you mean 'weights'?)"),
    ("  team: blue\n", "  team: blue\n  behaviour: positions\n", "behaviour: positions",
     "optimize.behaviour: 'positions' is not allowed; expected one of position, outcome, engagement"),
]


@pytest.mark.parametrize("old, new, needle, message", YAML_ERRORS, ids=[e[2] for e in YAML_ERRORS])
def test_yaml_errors_name_file_line_key_and_expectation(tmp_path, old, new, needle, message):
    path = with_change(tmp_path, YAML, old, new, ".yaml")
    with pytest.raises(swarm_evolve.MissionError) as info:
        swarm_evolve.load_mission(path)
    assert str(info.value).startswith(f"{path}:{line_of(path, needle)}: ")
    assert message in str(info.value)


def test_the_section_names_a_behaviour_in_either_form_and_the_dump_keeps_it(tmp_path):
    assert swarm_evolve.load_mission(TUNED.with_suffix(".yaml")).optimize.behaviour == ""  # not named: the default
    from_yaml = swarm_evolve.load_mission(with_change(tmp_path, YAML, "  team: blue\n", "  team: blue\n  behaviour: "
                                                      "outcome\n", ".yaml")).optimize
    from_xml = swarm_evolve.load_mission(with_change(tmp_path, XML, '<optimize team="blue">',
                                                     '<optimize team="blue" behaviour="outcome">', ".xml")).optimize
    assert from_yaml == from_xml and from_yaml.behaviour == "outcome"
    spec = swarm_evolve.load_mission(tmp_path / "m.yaml")
    path = tmp_path / "dumped.yaml"
    path.write_text(dump_yaml(spec))
    assert "behaviour: outcome" in path.read_text() and swarm_evolve.load_mission(path).optimize == spec.optimize


def test_a_gain_set_twice_is_refused(tmp_path):
    twice = "  - team: blue\n    slot: controller\n    param: heading_kp\n  - entity: 2"
    path = with_change(tmp_path, YAML, "  - entity: 2", twice, ".yaml")
    with pytest.raises(swarm_evolve.MissionError, match=r"optimize.gains\[1\]: entities\[0\].controller.heading_kp is "
                                                 r"already set by gains\[0\]; expected each parameter in one gain"):
        swarm_evolve.load_mission(path)


def test_an_empty_section_is_refused(tmp_path):
    start = YAML.index("optimize:")
    path = tmp_path / "m.yaml"
    path.write_text(YAML[:start] + "optimize: {team: blue}\n")
    with pytest.raises(swarm_evolve.MissionError, match="optimize: declares nothing to train; expected a 'weights' or a "
                                                 "'gains' entry"):
        swarm_evolve.load_mission(path)


def test_xml_errors_name_the_line(tmp_path):
    path = with_change(tmp_path, XML, 'param="altitude_gain"', 'param="stop_radius"', ".xml")
    with pytest.raises(swarm_evolve.MissionError) as info:
        swarm_evolve.load_mission(path)
    assert str(info.value).startswith(f"{path}:{line_of(path, 'stop_radius')}: optimize.gains[1].param: parameter "
                                      f"'stop_radius' of controller plugin 'simple_quadrotor_lqr' is not tunable")
