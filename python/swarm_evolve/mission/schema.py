"""The mission schema: which keys each section takes, their types, defaults and ranges.

The engine declares the fields of the run, team, entity and policy sections, beside the structs that
hold them (cpp/include/swarm/config.h), and exports them as `_core.MISSION_SCHEMA`; the mission's own
structure (its sections and lists, the `optimize` section) is written here. Plugin parameters are not
listed either: they come from the engine's registry, so one table drives validation,
`swarm-run --list-plugins` and the docs.
"""

from __future__ import annotations

from dataclasses import dataclass

from swarm_evolve import _core
from swarm_evolve.optim.behaviour import BEHAVIOURS, DEFAULT_BEHAVIOUR

REQUIRED = object()
POSITION_LIMIT = _core.POSITION_LIMIT  # m from the origin, for every position (config.h says why)


@dataclass(frozen=True)
class Field:
    name: str
    kind: str  # float | int | seed | bool | str | strs | vec3 | interval | colour | names | layers | section | list | plugin | plugins
    default: object = REQUIRED
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] = ()
    sub: tuple["Field", ...] = ()  # fields of a section, or of each list item
    plugin_kind: str = ""          # for plugin fields and plugin lists
    doc: str = ""
    in_file: bool = True           # False: set by a layout, never written in a mission file


def _field(row: dict) -> Field:
    return Field(row["name"], row["kind"], REQUIRED if row["required"] else row["default"], row["min"], row["max"],
                 row["choices"], tuple(_field(r) for r in row["sub"]), row["plugin_kind"], row["doc"], row["in_file"])


# Every field of the engine's sections, as its spec carries it (swarm_evolve.mission.spec), and the keys a
# mission file may write in each.
TABLES = {section: tuple(_field(row) for row in rows) for section, rows in _core.MISSION_SCHEMA.items()}
TABLES["spawn"] = next(f.sub for f in TABLES["entity"] if f.name == "spawn")  # the one nested section
RUN, TEAM, SPAWN, ENTITY, POLICY = (tuple(f for f in TABLES[s] if f.in_file)
                                    for s in ("run", "team", "spawn", "entity", "policy"))

# The `optimize` section: what a member vector holds (docs/training.md).
COPIES = ("shared", "per_team", "per_group", "per_agent")
SLOTS = tuple(f.name for f in ENTITY if f.kind in ("plugin", "plugins"))
CHAINS = tuple(f.name for f in ENTITY if f.kind == "plugins")  # slots holding one plugin or a list, in order


def split_slot(slot: str) -> tuple[str, int] | None:
    """A gain's slot as (slot, index): `safety` is a chain's first (or only) plugin, `safety[k]` its k-th,
    from 0; None for a spelling that names no slot."""
    name, bracket, rest = slot.partition("[")
    if not bracket:
        return (slot, 0) if slot in SLOTS else None
    if name in CHAINS and rest.endswith("]") and rest[:-1].isdigit() and len(rest) <= 7:
        return name, int(rest[:-1])
    return None


WEIGHTS = (
    Field("policy", "str", doc="the policy network whose weights are trained"),
    Field("copies", "str", "shared", choices=COPIES, doc="one network for all its agents, or a copy per team, group or agent"),
)

GAIN = (
    Field("team", "str", "", doc="every entity group of this team (give team or entity)"),
    Field("entity", "int", None, lo=0, hi=1_000_000, doc="one entity group, by its index in entities"),
    Field("slot", "str", doc="which plugin of the group: " + ", ".join(SLOTS)
          + "; safety[k]: the k-th (from 0) of a safety list, safety being its first"),
    Field("param", "str", doc="a tunable float parameter of that plugin"),
    Field("min", "float", None, doc="lower bound; default: the parameter's"),
    Field("max", "float", None, doc="upper bound; default: the parameter's"),
    Field("scale", "float", None, doc="typical magnitude; the vector holds value / scale; default: the parameter's"),
)

# Blockwise optimization (issue #15): a block's own optimizer and settings; blocks not listed use the run's.
# The options are the algorithms' float options (swarm_evolve.optim); each must be one its algorithm takes.
BLOCK_ALGOS = ("es", "cem", "gass")
BLOCK_OPTIONS = ("weight_decay", "elite_frac", "extra_std", "beta", "gamma", "max_var_ratio", "sigma_floor",
                 "lr_decay")
BLOCK = (
    Field("name", "str", doc="a weights entry's policy (all its copies) or 'gains'"),
    Field("algo", "str", choices=BLOCK_ALGOS, doc="the block's optimizer"),
    Field("sigma", "float", None, lo=1e-12, hi=1e6, doc="sampling σ in the vector's units (gains: of their scale)"),
    Field("lr", "float", None, lo=1e-12, hi=1e6, doc="learning rate / smoothing; default: the run's"),
) + tuple(Field(name, "float", None, doc="an option of the block's algorithm") for name in BLOCK_OPTIONS)

OPTIMIZE = (
    Field("team", "str", "", doc="whose score is the fitness; default: the only team running the trained networks"),
    Field("weights", "list", (), sub=WEIGHTS),
    Field("gains", "list", (), sub=GAIN),
    Field("blocks", "list", (), sub=BLOCK),
    Field("behaviour", "str", "", choices=tuple(BEHAVIOURS),
          doc="the behaviour characterisation NS-ES and NSR-ES use (docs/training.md); default: "
          + DEFAULT_BEHAVIOUR + "; --option behaviour= overrides it"),
)

MISSION = (
    Field("name", "str"),
    Field("run", "section", sub=RUN),
    Field("teams", "list", sub=TEAM),
    Field("entities", "list", sub=ENTITY),
    Field("interactions", "list", (), plugin_kind="interaction"),
    Field("score", "plugin", {}, plugin_kind="metric", doc="the metric plugin (default combat_score) and its weights"),
    Field("policies", "list", (), sub=POLICY),
    Field("optimize", "section", None, sub=OPTIMIZE, doc="what training optimizes; default: one policy's weights"),
)

DEFAULT_METRIC = "combat_score"
