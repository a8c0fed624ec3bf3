"""Each class of mission error raises MissionError whose message names the file, line, key and what
was expected, with a did-you-mean for misspellings."""

import re

import pytest

import swarm_evolve
from tests.conftest import MISSIONS, one_agent_mission

BASE_XML = (MISSIONS / "base_attack_small.xml").read_text()
BASE_YAML = (MISSIONS / "base_attack_small.yaml").read_text()


def xml_with(tmp_path, old: str, new: str):
    assert old in BASE_XML
    path = tmp_path / "m.xml"
    path.write_text(BASE_XML.replace(old, new, 1))
    return path


def yaml_with(tmp_path, old: str, new: str):
    assert old in BASE_YAML
    path = tmp_path / "m.yaml"
    path.write_text(BASE_YAML.replace(old, new, 1))
    return path


def line_of(path, needle: str) -> int:
    for number, line in enumerate(path.read_text().splitlines(), start=1):
        if needle in line:
            return number
    raise AssertionError(needle)


def error_of(path, overrides=None) -> swarm_evolve.MissionError:
    with pytest.raises(swarm_evolve.MissionError) as info:
        swarm_evolve.load_mission(path, overrides)
    return info.value


def test_unknown_key_in_xml_names_line_and_suggests(tmp_path):
    path = xml_with(tmp_path, 'count="10"', 'cuont="10"')
    error = error_of(path)
    line = line_of(path, "cuont")
    assert str(error).startswith(f"{path}:{line}: entities[0].cuont: unknown key; expected one of ")
    assert "(did you mean 'count'?)" in str(error)
    assert error.line == line and error.file == str(path)


def test_unknown_plugin_parameter_in_yaml_suggests(tmp_path):
    path = yaml_with(tmp_path, "    plugin: fixed_wing_6dof\n", "    plugin: fixed_wing_6dof\n    max_thrst: 30\n")
    error = error_of(path)
    assert str(error).startswith(f"{path}:{line_of(path, 'max_thrst')}: entities[0].motion.max_thrst: unknown key")
    assert "(did you mean 'max_thrust'?)" in str(error)


def test_unknown_plugin_name_suggests(tmp_path):
    path = xml_with(tmp_path, 'plugin="fixed_wing_6dof"', 'plugin="fixed_wing_6dfo"')
    message = str(error_of(path))
    assert f":{line_of(path, '6dfo')}: entities[0].motion.plugin: unknown motion plugin 'fixed_wing_6dfo'" in message
    assert "(did you mean 'fixed_wing_6dof'?)" in message


def test_wrong_type_in_yaml(tmp_path):
    path = yaml_with(tmp_path, "count: 10", "count: '10'")
    message = str(error_of(path))
    assert re.search(rf":{line_of(path, 'count:')}: entities\[0\]\.count: wrong type; expected an integer, got str '10'",
                     message), message


def test_wrong_type_in_xml(tmp_path):
    path = xml_with(tmp_path, 'dt="0.1"', 'dt="fast"')
    message = str(error_of(path))
    assert f"{path}:{line_of(path, 'fast')}: run.dt: wrong type; expected a number, got 'fast'" == message


def test_value_out_of_range(tmp_path):
    path = yaml_with(tmp_path, "base_radius: 25", "base_radius: -3")
    message = str(error_of(path))
    assert f":{line_of(path, 'base_radius: -3')}: teams[0].base_radius: value -3 is out of range; expected a value in [0," \
           in message


def test_plugin_parameter_out_of_range(tmp_path):
    path = xml_with(tmp_path, '<autonomy plugin="neural"/>', '<autonomy plugin="neural" speed="5000"/>')
    assert "entities[0].autonomy.speed: value 5000 is out of range; expected a value in [0, 1000]" in str(error_of(path))


def test_bad_choice_suggests(tmp_path):
    path = xml_with(tmp_path, '<weapon plugin="gun"/>', '<weapon plugin="gun" hit_model="noisy_con"/>')
    message = str(error_of(path))
    assert "entities[0].weapon.hit_model: 'noisy_con' is not allowed; expected one of presented_area, noisy_cone" in message
    assert "(did you mean 'noisy_cone'?)" in message


def test_missing_required_field(tmp_path):
    path = yaml_with(tmp_path, "  duration: 60\n", "")
    message = str(error_of(path))
    assert f"{path}:{line_of(path, 'run:')}: run: missing required key 'duration'" in message


def test_malformed_xml_names_line(tmp_path):
    path = xml_with(tmp_path, '<interaction plugin="midair_fcl"/>', '<interaction plugin="midair_fcl">')
    message = str(error_of(path))
    assert message.startswith(f"{path}:") and "malformed XML" in message
    assert error_of(path).line is not None


def test_malformed_yaml_names_line(tmp_path):
    path = yaml_with(tmp_path, "  dt: 0.1\n", "  dt: [0.1\n")
    error = error_of(path)
    assert "malformed YAML" in str(error) and error.line is not None


def test_yaml_is_loaded_safely(tmp_path):
    path = tmp_path / "evil.yaml"
    path.write_text("name: !!python/object/apply:os.system ['echo pwned']\n")
    assert "malformed YAML" in str(error_of(path))


def test_duplicate_keys_are_rejected(tmp_path):
    path = yaml_with(tmp_path, "  dt: 0.1\n", "  dt: 0.1\n  dt: 0.2\n")
    assert "key 'dt' appears twice" in str(error_of(path))


def test_unknown_team_and_controller_mismatch(write_mission):
    message = str(error_of(write_mission(one_agent_mission(team="blu"))))
    assert "entities[0].team: unknown team 'blu'; expected one of blue, red (did you mean 'blue'?)" in message
    mismatch = one_agent_mission(controller={"plugin": "simple_quadrotor_lqr"})
    message = str(error_of(write_mission(mismatch)))
    assert "controller 'simple_quadrotor_lqr' cannot drive motion 'simple_aircraft'; expected one of simple_aircraft_pid" \
        in message


def test_missing_file_and_unknown_extension(tmp_path):
    assert "mission file not found" in str(error_of(tmp_path / "nope.xml"))
    other = tmp_path / "m.json"
    other.write_text("{}")
    assert "unknown mission file type '.json'" in str(error_of(other))


def test_override_errors_name_the_override(tmp_path):
    path = MISSIONS / "base_attack_small.xml"
    message = str(error_of(path, ["run.durration=5"]))
    assert message.startswith(f"{path}: override -O run.durration=5: run.durration: unknown key")
    assert "(did you mean 'duration'?)" in message
    assert "run.dt: value -1 is out of range" in str(error_of(path, ["run.dt=-1"]))
    assert "has no entry named 'green'" in str(error_of(path, ["teams.green.base_radius=3"]))
    assert "expected key.path=value" in str(error_of(path, ["run.dt"]))
