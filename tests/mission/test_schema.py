"""The mission schema has one source, the engine's field tables beside its config structs
(cpp/include/swarm/config.h): a field declared there is validated, carried by the spec, dumped and
compiled with no edit elsewhere. These tests walk the tables, so they hold for a field added later too."""

import dataclasses
import math

import pytest

import swarm_evolve
from swarm_evolve import _core
from swarm_evolve.mission import schema
from swarm_evolve.mission.dump import dump_yaml
from tests.conftest import MISSIONS, one_agent_mission

SMALL = MISSIONS / "base_attack_small.xml"
# Where the first of each tabled section sits: the override's key path, and its place in the spec and in the
# engine's read-back.
PLACES = {"run": ("run", lambda s: s.run, lambda e: e["run"]),
          "team": ("teams.0", lambda s: s.teams[0], lambda e: e["teams"][0]),
          "entity": ("entities.0", lambda s: s.entities[0], lambda e: e["groups"][0]),
          "policy": ("policies.0", lambda s: s.policies[0], lambda e: e["policies"][0])}


def engine_view(spec) -> dict:
    """The tabled values the engine filled from spec.engine_config(), read back through the same tables."""
    return _core._testing.mission_config(spec.engine_config())


def as_read_back(value):
    """An engine_config value as the tables read it back: an empty plugin slot is None, lists and sections
    item by item."""
    if isinstance(value, dict) and "name" in value and "params" in value:
        return value if value["name"] else None
    if isinstance(value, dict):
        return {k: as_read_back(v) for k, v in value.items()}
    if isinstance(value, list):
        return [as_read_back(v) for v in value]
    return value


def test_the_sections_are_the_engines_tables():
    for section, fields in (("run", schema.RUN), ("team", schema.TEAM), ("entity", schema.ENTITY),
                            ("policy", schema.POLICY)):
        rows = _core.MISSION_SCHEMA[section]
        assert [f.name for f in fields] == [r["name"] for r in rows if r["in_file"]]
    assert [f.name for f in schema.TABLES["policy"] if not f.in_file] == ["copies"]  # set by layouts only
    choices = {f.name: f.choices for f in schema.POLICY}
    assert choices["activation"] == _core.ACTIVATIONS and choices["precision"] == _core.PRECISIONS


@pytest.mark.parametrize("mission", sorted(MISSIONS.glob("*.yaml")), ids=lambda p: p.stem)
def test_the_engine_receives_every_field(mission):
    spec = swarm_evolve.load_mission(mission)
    sent = spec.engine_config()
    back = engine_view(spec)
    for key in ("run", "teams", "groups", "policies"):
        assert back[key] == as_read_back(sent[key])


def numeric_fields() -> list:
    """Every number with a default a mission may write, in every tabled section."""
    return [pytest.param(section, f, id=f"{section}.{f.name}") for section in PLACES for f in schema.TABLES[section]
            if f.in_file and f.kind in ("float", "int", "seed") and f.default is not schema.REQUIRED]


@pytest.mark.parametrize("section, field", numeric_fields())
def test_a_field_with_a_default_is_carried_from_file_to_engine(tmp_path, section, field):
    place, in_spec, in_engine = PLACES[section]
    value = field.default + 1  # in range for every such field today; the assertion below says if not
    assert field.hi is None or value <= field.hi
    spec = swarm_evolve.load_mission(SMALL, [f"{place}.{field.name}={value}"])
    assert getattr(in_spec(spec), field.name) == value
    dumped = tmp_path / "dumped.yaml"
    dumped.write_text(dump_yaml(spec))
    reread = swarm_evolve.load_mission(dumped)  # written, since it differs from the default, and read back
    assert dataclasses.replace(reread, source=spec.source) == spec
    assert in_engine(engine_view(spec))[field.name] == value


def test_compile_converts_the_missions_form_as_python_did(write_mission):
    """heading_deg and the spawn intervals reach the engine as the mission writes them; compile converts, the
    heading as math.radians rounds it, so every initial state is the one it was when Python converted."""
    assert math.radians(2.3) != 2.3 * math.pi / 180  # a heading the two roundings tell apart
    tree = one_agent_mission(count=3, heading_deg=2.3, min_spacing=0,
                             spawn={"x": [-300, -290], "y": [5, 5], "z": [100, 120]})
    spec = swarm_evolve.load_mission(write_mission(tree))
    data = _core.Data(_core.Model(spec.engine_config()))
    data.reset(7)
    assert (data.att[:, 2] == math.radians(2.3)).all()  # a point-mass aircraft keeps the heading it is given
    assert ((data.pos >= [-300, 5, 100]) & (data.pos <= [-290, 5, 120])).all()
