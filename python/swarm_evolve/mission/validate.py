"""Checking a mission tree against the schema and the plugin registry, and building the typed spec.

Every error names the file, the line (or the override that set the value), the key path, what was
expected and, for a misspelling, the closest valid name (mission/fields.py).
"""

from __future__ import annotations

import dataclasses

from swarm_evolve import registry
from swarm_evolve.mission import values
from swarm_evolve.mission.checks import check_mission
from swarm_evolve.mission.fields import Context, check_keys, checked_value, in_range, items, section
from swarm_evolve.mission.limits import check_limits
from swarm_evolve.mission.names import check_names
from swarm_evolve.mission.optimize import build_optimize
from swarm_evolve.mission.schema import DEFAULT_METRIC, ENTITY, MISSION, POLICY, POSITION_LIMIT, RUN, SPAWN, TEAM, Field
from swarm_evolve.mission.spec import EntitySpec, MissionSpec, PluginSpec, PolicySpec, RunSpec, SpawnSpec, TeamSpec


def plugin(ctx: Context, node, path: tuple, kind: str, default_name: str | None = None) -> PluginSpec:
    """A plugin reference: `plugin` names it, every other key is one of its parameters."""
    if not isinstance(node, dict):
        raise ctx.fail(path, f"must be a mapping with a 'plugin' key naming a {kind} plugin")
    known = registry.names(kind)
    name = node.get("plugin", default_name)
    if name is None:
        raise ctx.fail(path, "missing required key 'plugin'", f"a {kind} plugin: one of " + ", ".join(known))
    name = checked_value(ctx, Field("plugin", "str"), name, path + ("plugin",))
    info = registry.find(kind, name)
    if info is None:
        raise ctx.fail(path + ("plugin",), f"unknown {kind} plugin '{name}'", "one of " + ", ".join(known),
                       options=known, value=name)
    allowed = ["plugin"] + [p.name for p in info.params]
    check_keys(ctx, node, path, allowed, f"{kind} plugin '{name}'")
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
            return in_range(ctx, path, values.to_float(raw), p.min, p.max)
        if p.type == "int":
            return in_range(ctx, path, values.to_int(raw), p.min, p.max)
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
                    in_range(ctx, path, v, -POSITION_LIMIT, POSITION_LIMIT)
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
    for i, node in enumerate(items(ctx, top["teams"], ("teams",))):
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
    for i, node in enumerate(items(ctx, top["policies"], ("policies",))):
        policies.append(PolicySpec(**section(ctx, node, ("policies", i), POLICY, "a policy")))
    policy_names = [p.name for p in policies]
    _unique(ctx, ("policies",), policy_names, "policy")

    given = [_entity(ctx, node, ("entities", i), team_names, policy_names)
             for i, node in enumerate(items(ctx, top["entities"], ("entities",)))]
    check_names(ctx, ("entities",), [e.name for e in given], "entity group")  # defaults come from team names
    entities = _named(given)
    if not entities or sum(e.count for e in entities) == 0:
        raise ctx.fail(("entities",), "no agents", "at least one entity group with count > 0")
    _unique(ctx, ("entities",), [e.name for e in entities], "entity group")

    interactions = tuple(plugin(ctx, node, ("interactions", i), "interaction")
                         for i, node in enumerate(items(ctx, top["interactions"], ("interactions",))))
    score = plugin(ctx, top["score"], ("score",), "metric", DEFAULT_METRIC)
    optimize = None if top["optimize"] is None else build_optimize(ctx, top["optimize"], tuple(entities), team_names)
    spec = MissionSpec(top["name"], ctx.file, run, tuple(teams), tuple(entities), interactions, score,
                       tuple(policies), optimize)
    check_limits(ctx, spec)
    return dataclasses.replace(spec, warnings=check_mission(ctx, spec))


def plugin_chain(ctx: Context, node, path: tuple, kind: str) -> tuple[PluginSpec, ...]:
    """A chain slot: one plugin, or a list of them applied in order (item k at path[k]); left out: none."""
    if node is None or node == ():  # left out: the schema's default, none
        return ()
    if isinstance(node, dict):
        return (plugin(ctx, node, path, kind),)
    if not isinstance(node, list):
        raise ctx.fail(path, f"must be a {kind} plugin (a mapping with a 'plugin' key) or a list of them")
    if not node:
        raise ctx.fail(path, "is an empty list", f"one or more {kind} plugins; leave the key out for none")
    return tuple(plugin(ctx, item, path + (i,), kind) for i, item in enumerate(node))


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
    # The group's plugin slots, in the engine's table order (motion before the controller it pairs with).
    # A slot left out is none, but for the controller: the motion model's own; required ones section() checked.
    plugins = {}
    for field in ENTITY:
        where, given = path + (field.name,), raw[field.name]
        if field.kind == "plugins":
            plugins[field.name] = plugin_chain(ctx, given, where, field.plugin_kind)
            continue
        if field.kind != "plugin":
            continue
        if field.name != "controller":
            plugins[field.name] = None if given is None else plugin(ctx, given, where, field.plugin_kind)
            continue
        motion = plugins["motion"].name
        pairs = registry.find("motion", motion).pairs_with
        default = pairs[0] if pairs else None
        controller = plugin(ctx, given if given is not None else {"plugin": default}, where, field.plugin_kind, default)
        if motion not in registry.find("controller", controller.name).pairs_with:
            raise ctx.fail(where + ("plugin",), f"controller '{controller.name}' cannot drive motion '{motion}'",
                           "one of " + ", ".join(c.name for c in registry.plugins()
                                                 if c.kind == "controller" and motion in c.pairs_with))
        plugins[field.name] = controller
    return EntitySpec(**{**raw, "spawn": spawn, **plugins})
