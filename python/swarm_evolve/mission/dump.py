"""A MissionSpec back to a mission tree (YAML syntax) that load_mission reads to the same spec: how a run
folder keeps the resolved mission."""

from __future__ import annotations

import dataclasses

import yaml

from swarm_evolve.mission.schema import ENTITY, POLICY, RUN, SPAWN, TEAM, Field
from swarm_evolve.mission.spec import MissionSpec, OptimizeSpec, PluginSpec

# content_hash hashes this YAML and policy files record the hash, so the layout existing missions dump to
# is frozen: these keys in this order, a tuple of them written only when one differs from its default.
# A field the schema gains later is written after them, in schema order, only when it differs from its
# default: adding a field changes no existing mission's hash.
_LAYOUT = {
    RUN: ("dt", "duration", "seed", "end_conditions"),
    TEAM: ("name", "colour", "base", "base_radius", ("allies",)),
    SPAWN: ("x", "y", "z"),
    ENTITY: ("name", "team", "count", "spawn", "heading_deg", "speed", "min_spacing", "motion", "controller",
             "autonomy", ("policy",), ("enter_time", "enter_rate"), ("safety",), ("weapon",)),
    POLICY: ("name", "layers", "activation", ("precision",)),
}


def _plugin(spec: PluginSpec | None) -> dict | None:
    return None if spec is None else {"plugin": spec.name, **spec.params}


def _value(field: Field, value):
    if field.kind == "plugin":
        return _plugin(value)
    if field.kind == "plugins":  # one plugin as a mapping, as missions wrote it before lists: the same hash
        return _plugin(value[0]) if len(value) == 1 else [_plugin(p) for p in value]
    if field.kind == "section":
        return _section(value, field.sub)
    return list(value) if isinstance(value, tuple) else value


def _section(spec, fields: tuple[Field, ...]) -> dict:
    """One section's keys: its frozen layout, then the fields added since, each only when it is set."""
    by_name = {f.name: f for f in fields}
    layout = _LAYOUT[fields]
    laid_out = {name for entry in layout for name in ((entry,) if isinstance(entry, str) else entry)}
    out = {}
    for entry in layout + tuple((f.name,) for f in fields if f.name not in laid_out):
        always = isinstance(entry, str)
        names = (entry,) if always else entry
        if always or any(getattr(spec, n) != by_name[n].default for n in names):
            out.update((n, _value(by_name[n], getattr(spec, n))) for n in names)
    return out


def to_tree(spec: MissionSpec) -> dict:
    return {
        "name": spec.name,
        "run": _section(spec.run, RUN),
        "teams": [_section(t, TEAM) for t in spec.teams],
        "entities": [_section(e, ENTITY) for e in spec.entities],
        "interactions": [_plugin(i) for i in spec.interactions],
        "score": _plugin(spec.score),
        "policies": [_section(p, POLICY) for p in spec.policies],
        **({} if spec.optimize is None else {"optimize": _optimize(spec.optimize)}),
    }


def _optimize(spec: OptimizeSpec) -> dict:
    def gain(g) -> dict:
        where = {"team": g.team} if g.team else {"entity": g.entity}
        return {**where, "slot": g.slot, "param": g.param, "min": g.min, "max": g.max, "scale": g.scale}

    def block(b) -> dict:
        given = {"sigma": b.sigma, "lr": b.lr, **dict(b.options)}
        return {"name": b.name, "algo": b.algo, **{k: v for k, v in given.items() if v is not None}}

    # An empty team is the default (the only team flying the trained networks), which the schema takes only
    # when the key is absent: a run folder's mission.yaml must read back.
    return {**({"team": spec.team} if spec.team else {}), "weights": [dataclasses.asdict(w) for w in spec.weights],
            "gains": [gain(g) for g in spec.gains], **({"blocks": [block(b) for b in spec.blocks]} if spec.blocks else {}),
            **({"behaviour": spec.behaviour} if spec.behaviour else {})}


def dump_yaml(spec: MissionSpec) -> str:
    return yaml.safe_dump(to_tree(spec), sort_keys=False)


def content_hash(spec: MissionSpec) -> str:
    """SHA-256 of the mission's canonical YAML: equal for its XML and YAML forms, changed by any override."""
    import hashlib

    return hashlib.sha256(dump_yaml(spec).encode()).hexdigest()
