"""The typed mission: what `load_mission` returns, whichever syntax the file used."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from swarm_evolve.mission.schema import REQUIRED, TABLES, Field, split_slot


@dataclass(frozen=True)
class PluginSpec:
    name: str
    params: dict = field(default_factory=dict)  # every parameter, defaults filled in, choices as names

    def engine_params(self, info) -> dict[str, list[float]]:
        """Parameter values as the engine takes them: lists of floats, choices as indices."""
        out = {}
        for p in info.params:
            value = self.params[p.name]
            if p.type == "choice":
                out[p.name] = [float(p.choices.index(value))]
            elif p.type == "points":
                out[p.name] = [float(c) for point in value for c in point]
            else:
                out[p.name] = [float(value)]
        return out


_TYPES = {"float": float, "int": int, "seed": int, "str": str, "strs": tuple[str, ...],
          "vec3": tuple[float, float, float], "colour": tuple[int, int, int], "interval": tuple[float, float],
          "layers": tuple[int, ...], "names": tuple[str, ...], "plugin": PluginSpec | None,
          "plugins": tuple[PluginSpec, ...]}


def _spec_class(name: str, table: tuple[Field, ...], doc: str, **sections: type) -> type:
    """A frozen dataclass with an attribute per field of one of the engine's tables, defaulting as it does,
    so a field added to the table is carried from the file to the engine with no edit here. Keyword-only:
    the table's order, not the constructor's, is the mission's."""
    attributes = [(f.name, sections.get(f.name) or _TYPES[f.kind])
                  + (() if f.default is REQUIRED else (dataclasses.field(default=f.default),)) for f in table]
    return dataclasses.make_dataclass(name, attributes, frozen=True, kw_only=True,
                                      namespace={"__module__": __name__, "__doc__": doc})


RunSpec = _spec_class("RunSpec", TABLES["run"], "The run section: step, length, seed and end conditions.")
TeamSpec = _spec_class("TeamSpec", TABLES["team"], "One team: its name, colour, base and allies.")
SpawnSpec = _spec_class("SpawnSpec", TABLES["spawn"], "An entity group's spawn box: an interval per axis.")
EntitySpec = _spec_class("EntitySpec", TABLES["entity"], "One entity group; `name` is \"\" until build_spec gives "
                         "the default <team>.<k>.", spawn=SpawnSpec)
PolicySpec = _spec_class("PolicySpec", TABLES["policy"], "One policy network; `copies` is set by a layout "
                         "(per-agent copies, issue #15), never written in a mission.")


@dataclass(frozen=True)
class WeightsSpec:
    policy: str
    copies: str  # shared | per_team | per_group


@dataclass(frozen=True)
class GainSpec:
    team: str                 # as written: a team selector, or ""
    entity: int | None        # as written: one entity group, or None
    slot: str
    param: str
    min: float
    max: float
    scale: float
    entities: tuple[int, ...]  # the entity groups it sets, resolved from team or entity


@dataclass(frozen=True)
class BlockSpec:
    """One block's optimizer settings (blockwise optimization); None: the run's value."""

    name: str      # a weights entry's policy, covering all its copies, or "gains"
    algo: str
    sigma: float | None
    lr: float | None
    options: tuple[tuple[str, float], ...]  # the algorithm's options given, in schema order


@dataclass(frozen=True)
class OptimizeSpec:
    team: str
    weights: tuple[WeightsSpec, ...]
    gains: tuple[GainSpec, ...]
    blocks: tuple[BlockSpec, ...] = ()
    behaviour: str = ""  # the novelty optimizers' BC (optim/behaviour.py); "": theirs by default


@dataclass(frozen=True)
class MissionSpec:
    name: str
    source: str
    run: RunSpec
    teams: tuple[TeamSpec, ...]
    entities: tuple[EntitySpec, ...]
    interactions: tuple[PluginSpec, ...]
    score: PluginSpec
    policies: tuple[PolicySpec, ...]
    optimize: OptimizeSpec | None = None  # training only: the engine never sees it
    # Legal but suspicious, each located like an error (mission/checks.py): diagnostics of the file, not
    # part of the mission, so two files giving the same mission compare equal whatever their warnings.
    warnings: tuple[str, ...] = field(default=(), compare=False)

    @property
    def n_agents(self) -> int:
        return sum(e.count for e in self.entities)

    def engine_config(self) -> dict:
        """The plain dict `swarm_evolve._core.Model` compiles: each tabled section field by field, as the mission
        writes it (the engine's tables read it back, cpp/bindings/mission.cc), plugins with their engine
        parameters."""
        from swarm_evolve import registry

        def plugin(kind: str, spec: PluginSpec | None) -> dict:
            if spec is None:
                return {"name": "", "params": {}}
            return {"name": spec.name, "params": spec.engine_params(registry.find(kind, spec.name))}

        def fields(spec, table: tuple[Field, ...]) -> dict:
            out = {}
            for f in table:
                value = getattr(spec, f.name)
                out[f.name] = (plugin(f.plugin_kind, value) if f.kind == "plugin"
                               else tuple(plugin(f.plugin_kind, p) for p in value) if f.kind == "plugins"
                               else fields(value, f.sub) if f.kind == "section" else value)
            return out

        return {
            "name": self.name,
            "run": fields(self.run, TABLES["run"]),
            "teams": [fields(t, TABLES["team"]) for t in self.teams],
            "groups": [fields(e, TABLES["entity"]) for e in self.entities],
            "interactions": [plugin("interaction", i) for i in self.interactions],
            "metric": plugin("metric", self.score),
            "policies": [fields(p, TABLES["policy"]) for p in self.policies],
        }


def slot_plugin(entity, slot: str) -> PluginSpec | None:
    """The plugin an entity group runs in a gain's slot (schema.split_slot's spelling), or None."""
    name, index = split_slot(slot)
    value = getattr(entity, name)
    if isinstance(value, tuple):  # a chain: safety is its first plugin
        return value[index] if index < len(value) else None
    return value


def with_slot_plugin(entity, slot: str, plugin: PluginSpec):
    """The entity group with the plugin in `slot` (one slot_plugin finds) replaced."""
    name, index = split_slot(slot)
    value = getattr(entity, name)
    if isinstance(value, tuple):
        plugin = value[:index] + (plugin,) + value[index + 1:]
    return dataclasses.replace(entity, **{name: plugin})
