"""Several safety plugins on one entity group (issue #32 §9), as SCRIMMAGE stacks autonomies: `safety` takes
one plugin, as before, or a list applied in order, each seeing the command the one before it left."""

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve.mission import load_mission
from swarm_evolve.mission.dump import content_hash, dump_yaml
from tests.combat.combat_helpers import entity, mission
from tests.conftest import MISSIONS

AVOID = {"plugin": "avoidance", "avoid_distance": 40}
# Unarmed agents have 1 hit point: below 2 is damaged (it flies home), below 0.5 is not (it never retreats).
RETREAT_NOW = {"plugin": "retreat", "health_below": 2, "altitude": 80, "speed": 18}
RETREAT_NEVER = {"plugin": "retreat", "health_below": 0.5}


def pair(first, second):
    """Two aircraft 30 m apart flying east, group 0 (damaged) north of group 1 (sound); the blue base is far
    west. Each plugin alone commands group 0 differently: avoidance steers it north, away from its
    neighbour; retreat turns it about, through the south, home."""
    def aircraft(y, safety):
        extra = {} if safety is None else {"safety": safety}
        return entity("blue", 0, y, 100, motion="simple_aircraft", speed=25, min_spacing=0, **extra)

    return mission([aircraft(0, first), aircraft(-30, second)], duration=20, blue_base=(-2000, 0, 0))


def flown(write_mission, tree):
    return swarm_evolve.Simulator(write_mission(tree)).run(record=True).replay["pos"]


def test_each_plugin_sees_the_command_the_one_before_it_left(write_mission):
    avoid = flown(write_mission, pair(AVOID, AVOID))
    retreat = flown(write_mission, pair(RETREAT_NOW, RETREAT_NEVER))
    avoid_then_retreat = flown(write_mission, pair([AVOID, RETREAT_NOW], [AVOID, RETREAT_NEVER]))
    retreat_then_avoid = flown(write_mission, pair([RETREAT_NOW, AVOID], [RETREAT_NEVER, AVOID]))

    # Avoidance then retreat: retreat rewrites every command column of the damaged agent, so its flight is
    # retreat's to the bit; the sound agent keeps avoidance's edit, which retreat alone never makes.
    np.testing.assert_array_equal(avoid_then_retreat[:, 0], retreat[:, 0])
    assert retreat[:, 1, 1].max() == retreat[:, 1, 1].min() == -30.0  # alone, retreat leaves it flying straight
    assert avoid_then_retreat[:, 1, 1].min() < -45.0  # with avoidance first, it steers away, south
    # ... and the damaged agent goes home, which avoidance alone never sends it.
    assert avoid_then_retreat[-1, 0, 0] < -100.0 < avoid[-1, 0, 0]

    # Retreat then avoidance: avoidance edits the flight home while the neighbour is near, so the damaged
    # agent first breaks north (retreat alone turns it through the south, towards the neighbour), then
    # flies home (avoidance alone never does).
    assert retreat[:, 0, 1].max() <= 0.0
    assert retreat_then_avoid[:, 0, 1].max() > 15.0
    assert retreat_then_avoid[-1, 0, 0] < -100.0 < avoid[-1, 0, 0]
    assert not np.array_equal(retreat_then_avoid, avoid_then_retreat)


def test_one_plugin_written_as_a_list_is_the_same_mission(write_mission):
    mapping = load_mission(write_mission(pair(AVOID, RETREAT_NOW)))
    listed = load_mission(write_mission(pair([AVOID], [RETREAT_NOW])))
    assert listed.entities == mapping.entities
    assert content_hash(listed) == content_hash(mapping)
    assert "safety:\n    plugin: avoidance" in dump_yaml(listed)  # a mapping, as before lists existed


def test_a_list_dumps_and_reloads_to_the_same_spec(tmp_path, write_mission):
    spec = load_mission(write_mission(pair([RETREAT_NOW, AVOID], None)))
    assert [p.name for p in spec.entities[0].safety] == ["retreat", "avoidance"]
    assert spec.entities[1].safety == ()
    path = tmp_path / "dumped.yaml"
    path.write_text(dump_yaml(spec))
    again = load_mission(path)
    assert again.entities == spec.entities and content_hash(again) == content_hash(spec)


# The packaged missions' hashes before safety took lists: policy files record them (mission/dump.py).
HASHES = {
    "base_attack.yaml": "4f976fd651c772b71203b4a880ef935c74f56b91ba053935d9738a6ce453a9bf",
    "base_attack_large.yaml": "330075e2d3eeb31f4a3777cb361cc404e784eb77b563e1e85304e6df4869b6bb",
    "base_attack_simple.yaml": "c91bcf467d812d32f7c33fda38cc57577e0b0ef8ff38b15c93279fb6dc334923",
    "base_attack_small.yaml": "24a88793195a9c73f7d740ab384f956139d7ba630ff70f9d4b9570083edabe6a",
    "escorted_strike.yaml": "8f84dd5cbea72cacb36878e65c909f5ff688a81b2bc97322acdd293c8b093920",
    "free_for_all.yaml": "84b0ab818bde354e1d024c99d4a1fb4f371e3f73c6820a3b55d20ba80e6749d5",
    "team_match.yaml": "31d034e0e63cdc9550948bb3c7c2dc1537e93f998281bd7e0b38c074d531bf2a",
    "team_match_small.yaml": "a73271c4990b970682607093e1fe73f5c258412815a09a4053b0cfc8bd113842",
}


@pytest.mark.parametrize("name", sorted(HASHES))
def test_missions_with_one_safety_plugin_keep_their_hash(name):
    assert content_hash(load_mission(MISSIONS / name)) == HASHES[name]


BAD_LISTS = [
    ([], "entities[0].safety: is an empty list; expected one or more safety plugins; leave the key out for none"),
    ("avoidance", "entities[0].safety: must be a safety plugin (a mapping with a 'plugin' key) or a list of them"),
    ([AVOID, {"plugin": "retret"}],
     "entities[0].safety[1].plugin: unknown safety plugin 'retret'; expected one of avoidance, retreat "
     "(did you mean 'retreat'?)"),
    ([AVOID, {"plugin": "retreat", "health": 1}], "entities[0].safety[1].health: unknown key"),
    ([AVOID, "retreat"], "entities[0].safety[1]: must be a mapping with a 'plugin' key naming a safety plugin"),
]


@pytest.mark.parametrize("safety, message", BAD_LISTS, ids=[m.split(": ")[1] for _, m in BAD_LISTS])
def test_a_bad_list_is_a_located_one_line_error(write_mission, safety, message):
    path = write_mission(pair(safety, None))
    with pytest.raises(swarm_evolve.MissionError) as info:
        load_mission(path)
    text = str(info.value)
    assert text.startswith(f"{path}:") and "\n" not in text
    assert message in text


def test_a_gain_names_a_later_plugin_of_the_list(write_mission):
    # safety[1] is the list's second plugin; plain `safety` keeps naming the first.
    sim = swarm_evolve.Simulator(write_mission(pair([AVOID, RETREAT_NEVER], None)))
    tuned = sim.run(record=True, gains={(0, "safety[1]", "health_below"): 2.0, (0, "safety", "avoid_distance"): 30.0})
    written = flown(write_mission, pair([{**AVOID, "avoid_distance": 30.0}, {**RETREAT_NEVER, "health_below": 2.0}], None))
    np.testing.assert_array_equal(tuned.replay["pos"], written)
    with pytest.raises(ValueError, match=r"entities\[0\]\.safety\[2\]\.health_below: the group has 2 safety plugins"):
        sim.run(gains={(0, "safety[2]", "health_below"): 2.0})
    with pytest.raises(ValueError, match=r"entities\[0\]\.safety\[x\]\.health_below: 'safety\[x\]' is not a plugin slot"):
        sim.run(gains={(0, "safety[x]", "health_below"): 2.0})


def optimized(safety, slot):
    tree = pair(safety, None)
    tree["entities"][0]["autonomy"] = {"plugin": "straight"}
    tree["optimize"] = {"gains": [{"entity": 0, "slot": slot, "param": "health_below", "min": 0, "max": 5}]}
    return tree


def test_the_optimize_section_trains_a_later_plugin_of_the_list(write_mission):
    spec = load_mission(write_mission(optimized([AVOID, RETREAT_NEVER], "safety[1]")))
    assert spec.optimize.gains[0].slot == "safety[1]"
    from swarm_evolve.layout import mission_layout

    layout = mission_layout(swarm_evolve.Simulator(spec))
    gain = layout.blocks[-1].gains[0]
    assert gain.name == "entities[0].safety[1].health_below" and gain.initial == 0.5


@pytest.mark.parametrize("safety, slot, message", [
    ([AVOID, RETREAT_NEVER], "safety[2]", "optimize.gains[0].slot: entity group 0 has 2 safety plugins"),
    ([AVOID, RETREAT_NEVER], "safety[one]", "optimize.gains[0].slot: 'safety[one]' is not a plugin slot"),
    ([AVOID, RETREAT_NEVER], "safety", "optimize.gains[0].param: parameter 'health_below' of safety plugin "
                                       "'avoidance' does not exist"),
])
def test_bad_gain_slots_are_located_errors(write_mission, safety, slot, message):
    with pytest.raises(swarm_evolve.MissionError) as info:
        load_mission(write_mission(optimized(safety, slot)))
    assert message in str(info.value)


def xml_with(tmp_path, extra: str):
    """base_attack_small.xml with a second <safety> element after the attackers' first."""
    text = (MISSIONS / "base_attack_small.xml").read_text()
    first = '<safety plugin="avoidance"/>'
    assert text.count(first) == 1
    path = tmp_path / "stacked.xml"
    path.write_text(text.replace(first, first + "\n    " + extra))
    return path, text[:text.index(first)].count("\n") + 2  # the second element's line


def test_xml_repeats_the_element_for_a_list(tmp_path):
    path, _ = xml_with(tmp_path, '<safety plugin="retreat" health_below="2"/>')
    stacked = load_mission(path)
    plain = load_mission(MISSIONS / "base_attack_small.xml")
    k = next(i for i, e in enumerate(plain.entities) if e.safety)
    assert [p.name for p in stacked.entities[k].safety] == ["avoidance", "retreat"]
    assert stacked.entities[k].safety[0] == plain.entities[k].safety[0]
    assert stacked.entities[k].safety[1].params["health_below"] == 2.0


def test_an_xml_list_error_names_the_element_line(tmp_path):
    path, line = xml_with(tmp_path, '<safety plugin="retret"/>')
    with pytest.raises(swarm_evolve.MissionError) as info:
        load_mission(path)
    assert str(info.value).startswith(f"{path}:{line}: entities[0].safety[1].plugin: unknown safety plugin 'retret'")


def test_the_xml_reader_repeats_every_chain_slot():
    from swarm_evolve.mission.schema import CHAINS
    from swarm_evolve.mission.source import XML_CHAINS

    assert XML_CHAINS == CHAINS


def test_check_lists_the_plugins_in_order(write_mission):
    from swarm_evolve.cli.run import check_report

    report = check_report(swarm_evolve.Simulator(write_mission(pair([RETREAT_NOW, AVOID], AVOID))))
    assert "safety retreat then avoidance" in report.splitlines()[3]
    assert "safety avoidance," in report.splitlines()[4]


def test_an_override_sets_one_plugin_of_the_list_by_index_or_name(write_mission):
    path = write_mission(pair([RETREAT_NOW, AVOID], None))
    by_index = load_mission(path, ["entities.0.safety.1.avoid_distance=33"])
    by_name = load_mission(path, ["entities.0.safety.avoidance.avoid_distance=33"])
    assert by_index.entities[0].safety[1].params["avoid_distance"] == 33.0
    assert by_name.entities == by_index.entities


def test_a_later_plugin_of_a_lone_plugin_is_an_error(write_mission):
    with pytest.raises(swarm_evolve.MissionError) as info:
        load_mission(write_mission(optimized(RETREAT_NEVER, "safety[1]")))
    assert "optimize.gains[0].slot: entity group 0 has 1 safety plugin; expected a slot the group fills" in str(info.value)
    sim = swarm_evolve.Simulator(write_mission(pair(RETREAT_NEVER, None)))
    with pytest.raises(ValueError, match=r"entities\[0\]\.safety\[1\]\.health_below: the group has 1 safety plugin "):
        sim.run(gains={(0, "safety[1]", "health_below"): 2.0})
