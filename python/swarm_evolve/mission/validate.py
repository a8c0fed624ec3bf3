"""Checking a mission tree against the schema and the plugin registry, and building the typed spec.

Every error names the file, the line (or the override that set the value), the key path, what was
expected and, for a misspelling, the closest valid name.
"""

from __future__ import annotations

import dataclasses
import difflib

from swarm_evolve import registry
from swarm_evolve.errors import MissionError
from swarm_evolve.mission import values
from swarm_evolve.mission.checks import check_mission
from swarm_evolve.mission.limits import check_limits
from swarm_evolve.mission.names import check_names
from swarm_evolve.mission.optimize import build_optimize
from swarm_evolve.mission.schema import DEFAULT_METRIC, ENTITY, MISSION, POLICY, POSITION_LIMIT, REQUIRED, RUN, SPAWN, TEAM, Field
from swarm_evolve.mission.spec import EntitySpec, MissionSpec, PluginSpec, PolicySpec, RunSpec, SpawnSpec, TeamSpec


_SHOWN = 40  # characters of a user's key or value quoted in a message
# Far past any network the engine can hold (check_limits then names the parameter count); a 400-digit size
# would make that count too big for the float a message prints it as.
MAX_LAYER = 10**15


def _short(text: str) -> str:
    text = values.printable(text)
    return text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."


def key_name(path: tuple) -> str:
    out = ""
    for part in path:
        part = part if isinstance(part, int) else _short(str(part))
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out or "(mission)"


def _number(value) -> str:
    """A value for a message: `:g` fails on ints too big for a float, and hides most of their digits."""
    if isinstance(value, int) and abs(value) >= 10**15:
        return f"{'-' if value < 0 else ''}{len(str(abs(value)))}-digit integer"
    return f"{value:g}"


class Context:
    def __init__(self, file: str, lines: dict, overrides: dict):
        self.file = file
        self.lines = lines
        self.overrides = overrides  # key path -> the override text that set it

    def where(self, path: tuple) -> tuple[str, int | None]:
        for i in range(len(path), -1, -1):
            if path[:i] in self.overrides:
                return f"{self.file}: override -O {self.overrides[path[:i]]}", None
            if path[:i] in self.lines:
                line = self.lines[path[:i]]
                return f"{self.file}:{line}", line
        return self.file, None

    def fail(self, path: tuple, problem: str, expected: str | None = None, options=(), value=None) -> MissionError:
        """An error at `path`; with `options`, the closest one to `value` (default: the key) is suggested."""
        where, line = self.where(path)
        message = f"{where}: {key_name(path)}: {problem}"
        if expected:
            message += f"; expected {expected}"
        probe = _short(str(value if value is not None else (path[-1] if path else "")))  # difflib is quadratic
        close = difflib.get_close_matches(str(probe), [str(o) for o in options], n=1) if options else []
        if close:
            message += f" (did you mean '{close[0]}'?)"
        return MissionError(message, file=self.file, line=line, key=key_name(path))

    def warn(self, path: tuple, problem: str, advice: str | None = None) -> str:
        """A warning at `path`, located and worded as an error is: legal, but likely not what was meant."""
        where, _ = self.where(path)
        return f"{where}: {key_name(path)}: {problem}" + (f"; {advice}" if advice else "")


def _check_keys(ctx: Context, node, path: tuple, allowed: list[str], what: str) -> dict:
    if not isinstance(node, dict):
        raise ctx.fail(path, f"{what} must be a mapping", f"keys among {', '.join(allowed)}")
    for key in node:
        if key not in allowed:
            raise ctx.fail(path + (key,), "unknown key", "one of " + ", ".join(allowed), allowed)
    return node


def _range(ctx: Context, path: tuple, value, lo, hi):
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        lo_text = "-inf" if lo is None or lo <= -1e299 else f"{lo:g}"
        hi_text = "inf" if hi is None or hi >= 1e299 else f"{hi:g}"
        raise ctx.fail(path, f"value {_number(value)} is out of range", f"a value in [{lo_text}, {hi_text}]")
    return value


def _scalar(ctx: Context, field: Field, raw, path: tuple):
    kind = field.kind
    if kind == "float":
        return _range(ctx, path, values.to_float(raw), field.lo, field.hi)
    if kind == "int":
        return _range(ctx, path, values.to_int(raw), field.lo, field.hi)
    if kind == "seed":
        return _range(ctx, path, values.to_int(raw, "a non-negative integer"), 0, 2**64 - 1)
    if kind == "bool":
        return values.to_bool(raw)
    if kind == "strs":
        return tuple(values.to_names(raw))
    if kind == "str":
        text = values.to_str(raw)
        if field.choices and text not in field.choices:
            raise ctx.fail(path, f"'{text}' is not allowed", "one of " + ", ".join(field.choices))
        return text
    if kind == "vec3":
        return tuple(_range(ctx, path, v, field.lo, field.hi) for v in values.to_floats(raw, 3, "three numbers x y z"))
    if kind == "interval":
        lo, hi = (_range(ctx, path, v, field.lo, field.hi) for v in values.to_floats(raw, 2, "two numbers lo hi"))
        if lo > hi:
            raise ctx.fail(path, f"lower bound {lo:g} is above upper bound {hi:g}", "lo <= hi")
        return (lo, hi)
    if kind == "colour":
        return tuple(_range(ctx, path, v, field.lo, field.hi) for v in values.to_ints(raw, 3, "three integers r g b"))
    if kind == "layers":
        layers = values.to_ints(raw, None, "a list of layer sizes")
        if len(layers) < 2 or min(layers) < 1:
            raise ctx.fail(path, "invalid layer sizes", "at least two positive sizes, input first")
        if max(layers) > MAX_LAYER:
            raise ctx.fail(path, f"layer size {_number(max(layers))} is out of range", f"sizes up to {MAX_LAYER}")
        return tuple(layers)
    if kind == "names":
        names = values.to_names(raw)
        known = registry.names(field.plugin_kind)
        for i, name in enumerate(names):
            if name not in known:
                raise ctx.fail(path + (i,), f"unknown {field.plugin_kind} '{name}'", "one of " + ", ".join(known),
                               options=known, value=name)
        return tuple(names)
    raise AssertionError(f"schema kind {kind}")


def _value(ctx: Context, field: Field, raw, path: tuple):
    try:
        return _scalar(ctx, field, raw, path)
    except values.Invalid as invalid:
        raise ctx.fail(path, invalid.problem, invalid.expected) from None


def section(ctx: Context, node, path: tuple, fields: tuple[Field, ...], what: str) -> dict:
    """Validates one mapping against `fields`; plugin, section and list fields are returned raw."""
    node = _check_keys(ctx, node, path, [f.name for f in fields], what)
    out = {}
    for field in fields:
        if field.name not in node:
            if field.default is REQUIRED:
                raise ctx.fail(path, f"missing required key '{field.name}'", field.doc or field.kind)
            out[field.name] = field.default
        elif field.kind in ("section", "list", "plugin"):
            out[field.name] = node[field.name]
        else:
            out[field.name] = _value(ctx, field, node[field.name], path + (field.name,))
    return out


def _items(ctx: Context, node, path: tuple) -> list:
    if not isinstance(node, (list, tuple)):  # tuples are schema defaults
        raise ctx.fail(path, "must be a list", "a list of entries")
    return node


def plugin(ctx: Context, node, path: tuple, kind: str, default_name: str | None = None) -> PluginSpec:
    """A plugin reference: `plugin` names it, every other key is one of its parameters."""
    if not isinstance(node, dict):
        raise ctx.fail(path, f"must be a mapping with a 'plugin' key naming a {kind} plugin")
    known = registry.names(kind)
    name = node.get("plugin", default_name)
    if name is None:
        raise ctx.fail(path, "missing required key 'plugin'", f"a {kind} plugin: one of " + ", ".join(known))
    name = _value(ctx, Field("plugin", "str"), name, path + ("plugin",))
    info = registry.find(kind, name)
    if info is None:
        raise ctx.fail(path + ("plugin",), f"unknown {kind} plugin '{name}'", "one of " + ", ".join(known),
                       options=known, value=name)
    allowed = ["plugin"] + [p.name for p in info.params]
    _check_keys(ctx, node, path, allowed, f"{kind} plugin '{name}'")
    params = {}
    for p in info.params:
        if p.name not in node:
            params[p.name] = p.default_value
            continue
        params[p.name] = _param(ctx, p, node[p.name], path + (p.name,))
    return PluginSpec(name, params)


def _param(ctx: Context, p, raw, path: tuple):
    try:
        if p.type == "float":
            return _range(ctx, path, values.to_float(raw), p.min, p.max)
        if p.type == "int":
            return _range(ctx, path, values.to_int(raw), p.min, p.max)
        if p.type == "bool":
            return values.to_bool(raw)
        if p.type == "choice":
            text = values.to_str(raw)
            if text not in p.choices:
                raise ctx.fail(path, f"'{text}' is not allowed", "one of " + ", ".join(p.choices),
                               options=p.choices, value=text)
            return text
        if p.type == "points":
            points = values.to_points(raw)
            for point in points:
                for v in point:
                    _range(ctx, path, v, -POSITION_LIMIT, POSITION_LIMIT)
            return points
    except values.Invalid as invalid:
        raise ctx.fail(path, invalid.problem, invalid.expected) from None
    raise AssertionError(f"param type {p.type}")


def _unique(ctx: Context, path: tuple, names: list[str], what: str) -> None:
    seen = set()
    for i, name in enumerate(names):
        if name in seen:
            raise ctx.fail(path + (i, "name"), f"{what} '{name}' is defined twice", "unique names")
        seen.add(name)


def build_spec(ctx: Context, tree) -> MissionSpec:
    top = section(ctx, tree, (), MISSION, "the mission")
    run = RunSpec(**section(ctx, top["run"], ("run",), RUN, "run"))

    teams = []
    for i, node in enumerate(_items(ctx, top["teams"], ("teams",))):
        teams.append(TeamSpec(**section(ctx, node, ("teams", i), TEAM, "a team")))
    if not teams:
        raise ctx.fail(("teams",), "no teams", "at least one team")
    team_names = [t.name for t in teams]
    check_names(ctx, ("teams",), team_names, "team", fold_case=True)
    _unique(ctx, ("teams",), team_names, "team")
    for i, team in enumerate(teams):
        for k, ally in enumerate(team.allies):
            if ally not in team_names or ally == team.name:
                raise ctx.fail(("teams", i, "allies", k), f"'{ally}' is not another team",
                               "one of " + ", ".join(n for n in team_names if n != team.name),
                               options=team_names, value=ally)

    policies = []
    for i, node in enumerate(_items(ctx, top["policies"], ("policies",))):
        policies.append(PolicySpec(**section(ctx, node, ("policies", i), POLICY, "a policy")))
    policy_names = [p.name for p in policies]
    _unique(ctx, ("policies",), policy_names, "policy")

    given = [_entity(ctx, node, ("entities", i), team_names, policy_names)
             for i, node in enumerate(_items(ctx, top["entities"], ("entities",)))]
    check_names(ctx, ("entities",), [e.name for e in given], "entity group")  # defaults come from team names
    entities = _named(given)
    if not entities or sum(e.count for e in entities) == 0:
        raise ctx.fail(("entities",), "no agents", "at least one entity group with count > 0")
    _unique(ctx, ("entities",), [e.name for e in entities], "entity group")

    interactions = tuple(plugin(ctx, node, ("interactions", i), "interaction")
                         for i, node in enumerate(_items(ctx, top["interactions"], ("interactions",))))
    score = plugin(ctx, top["score"], ("score",), "metric", DEFAULT_METRIC)
    optimize = None if top["optimize"] is None else build_optimize(ctx, top["optimize"], tuple(entities), team_names)
    spec = MissionSpec(top["name"], ctx.file, run, tuple(teams), tuple(entities), interactions, score,
                       tuple(policies), optimize)
    check_limits(ctx, spec)
    return dataclasses.replace(spec, warnings=check_mission(ctx, spec))


def _named(entities: list[EntitySpec]) -> list[EntitySpec]:
    """Gives each unnamed group the engine's default label: <team>.<k>, its k-th group of the team."""
    out, of_team = [], {}
    for e in entities:
        k = of_team.get(e.team, 0)
        of_team[e.team] = k + 1
        out.append(e if e.name else dataclasses.replace(e, name=f"{e.team}.{k}"))
    return out


def _entity(ctx: Context, node, path: tuple, team_names: list[str], policy_names: list[str]) -> EntitySpec:
    raw = section(ctx, node, path, ENTITY, "an entity group")
    if raw["team"] not in team_names:
        raise ctx.fail(path + ("team",), f"unknown team '{raw['team']}'", "one of " + ", ".join(team_names),
                       options=team_names, value=raw["team"])
    if raw["policy"] and raw["policy"] not in policy_names:
        raise ctx.fail(path + ("policy",), f"unknown policy '{raw['policy']}'",
                       "one of " + ", ".join(policy_names) if policy_names else "a policy defined under 'policies'",
                       options=policy_names, value=raw["policy"])
    spawn = SpawnSpec(**section(ctx, raw["spawn"], path + ("spawn",), SPAWN, "spawn"))
    motion = plugin(ctx, raw["motion"], path + ("motion",), "motion")
    motion_info = registry.find("motion", motion.name)
    default_controller = motion_info.pairs_with[0] if motion_info.pairs_with else None
    controller_node = raw["controller"] if raw["controller"] is not None else {"plugin": default_controller}
    controller = plugin(ctx, controller_node, path + ("controller",), "controller", default_controller)
    if motion.name not in registry.find("controller", controller.name).pairs_with:
        raise ctx.fail(path + ("controller", "plugin"), f"controller '{controller.name}' cannot drive motion '{motion.name}'",
                       "one of " + ", ".join(c.name for c in registry.plugins()
                                             if c.kind == "controller" and motion.name in c.pairs_with))
    autonomy = plugin(ctx, raw["autonomy"], path + ("autonomy",), "autonomy")
    safety = None if raw["safety"] is None else plugin(ctx, raw["safety"], path + ("safety",), "safety")
    weapon = None if raw["weapon"] is None else plugin(ctx, raw["weapon"], path + ("weapon",), "weapon")
    return EntitySpec(**{**raw, "spawn": spawn, "motion": motion, "controller": controller, "autonomy": autonomy,
                         "safety": safety, "weapon": weapon})
