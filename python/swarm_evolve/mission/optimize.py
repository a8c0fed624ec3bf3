"""Validating the mission's `optimize` section: which networks and plugin parameters a member vector holds.

Everything a layout needs is checked here, where the file's lines are known, so a layout built from a
validated mission cannot fail on the user's input.
"""

from __future__ import annotations

from swarm_evolve import _core, registry
from swarm_evolve.mission.fields import items, section
from swarm_evolve.mission.schema import BLOCK, BLOCK_OPTIONS, CHAINS, GAIN, OPTIMIZE, SLOTS, WEIGHTS, split_slot
from swarm_evolve.mission.spec import BlockSpec, EntitySpec, GainSpec, OptimizeSpec, WeightsSpec, slot_plugin

GAINS_BLOCK = "gains"  # the block all of a layout's gains are in

IMPLICIT_POLICY = _core.DEFAULT_POLICY_NAME  # what a neural group that names no policy runs


def build_optimize(ctx, node, entities: tuple[EntitySpec, ...], team_names: list[str]) -> OptimizeSpec:
    path = ("optimize",)
    raw = section(ctx, node, path, OPTIMIZE, "the optimize section")
    if raw["team"] and raw["team"] not in team_names:
        raise ctx.fail(path + ("team",), f"unknown team '{raw['team']}'", "one of " + ", ".join(team_names),
                       options=team_names, value=raw["team"])
    running = sorted({e.policy or IMPLICIT_POLICY for e in entities if e.autonomy.name == "neural" and e.count})
    weights = []
    for i, item in enumerate(items(ctx, raw["weights"], path + ("weights",))):
        where = path + ("weights", i)
        spec = WeightsSpec(**section(ctx, item, where, WEIGHTS, "a weights entry"))
        if spec.policy not in running:
            raise ctx.fail(where + ("policy",), f"no entity group runs policy '{spec.policy}'",
                           "a policy run by a neural group: " + (", ".join(running) or "none"),
                           options=running, value=spec.policy)
        if spec.policy in (w.policy for w in weights):
            raise ctx.fail(where + ("policy",), f"policy '{spec.policy}' is listed twice", "each policy once")
        weights.append(spec)
    gains = [_gain(ctx, item, path + ("gains", i), entities, team_names)
             for i, item in enumerate(items(ctx, raw["gains"], path + ("gains",)))]
    seen = {}
    for i, gain in enumerate(gains):
        for entity in gain.entities:
            key = (entity, gain.slot, gain.param)
            if key in seen:
                raise ctx.fail(path + ("gains", i), f"entities[{entity}].{gain.slot}.{gain.param} is already "
                               f"set by gains[{seen[key]}]", "each parameter in one gain")
            seen[key] = i
    if not weights and not gains:
        raise ctx.fail(path, "declares nothing to train", "a 'weights' or a 'gains' entry")
    names = [w.policy for w in weights] + ([GAINS_BLOCK] if gains else [])
    blocks = []
    for i, item in enumerate(items(ctx, raw["blocks"], path + ("blocks",))):
        blocks.append(_block(ctx, item, path + ("blocks", i), names))
        if blocks[-1].name in (b.name for b in blocks[:-1]):
            raise ctx.fail(path + ("blocks", i, "name"), f"block '{blocks[-1].name}' is set twice", "each block once")
    return OptimizeSpec(raw["team"], tuple(weights), tuple(gains), tuple(blocks), raw["behaviour"])


def _block(ctx, node, where: tuple, names: list[str]) -> BlockSpec:
    from swarm_evolve.optim import OPTIMIZERS
    from swarm_evolve.optim.base import option_names

    raw = section(ctx, node, where, BLOCK, "a blocks entry")
    if raw["name"] not in names:
        raise ctx.fail(where + ("name",), f"the section trains no block '{raw['name']}'",
                       "a weights entry's policy or 'gains': " + ", ".join(names), options=names, value=raw["name"])
    takes = option_names(OPTIMIZERS[raw["algo"]])
    for key in BLOCK_OPTIONS:
        if raw[key] is not None and key not in takes:
            raise ctx.fail(where + (key,), f"{raw['algo']} has no option '{key}'",
                           "one of " + ", ".join(k for k in BLOCK_OPTIONS if k in takes))
    options = tuple((k, float(raw[k])) for k in BLOCK_OPTIONS if raw[k] is not None)
    return BlockSpec(raw["name"], raw["algo"], raw["sigma"], raw["lr"], options)


def _gain(ctx, node, where: tuple, entities, team_names) -> GainSpec:

    raw = section(ctx, node, where, GAIN, "a gains entry")
    if bool(raw["team"]) == (raw["entity"] is not None):
        raise ctx.fail(where, "names its entity groups twice or not at all", "exactly one of 'team' or 'entity'")
    if raw["team"]:
        if raw["team"] not in team_names:
            raise ctx.fail(where + ("team",), f"unknown team '{raw['team']}'", "one of " + ", ".join(team_names),
                           options=team_names, value=raw["team"])
        groups = tuple(i for i, e in enumerate(entities) if e.team == raw["team"])
        if not groups:
            raise ctx.fail(where + ("team",), f"team '{raw['team']}' has no entity groups", "a team with agents")
    else:
        if raw["entity"] >= len(entities):
            raise ctx.fail(where + ("entity",), f"there is no entity group {raw['entity']}",
                           f"an index below {len(entities)}")
        groups = (raw["entity"],)
    slot, name = raw["slot"], raw["param"]
    if split_slot(slot) is None:
        chains = ", ".join(f"{c}[1]" for c in CHAINS)
        raise ctx.fail(where + ("slot",), f"'{slot}' is not a plugin slot", f"one of {', '.join(SLOTS)}, or {chains}...",
                       options=SLOTS, value=slot)
    kind, index = split_slot(slot)
    plugins = [slot_plugin(entities[g], slot) for g in groups]
    if any(p is None for p in plugins):
        g = groups[[p is None for p in plugins].index(True)]
        held = len(getattr(entities[g], kind))
        problem = (f"entity group {g} has no {slot} plugin" if index == 0 else
                   f"entity group {g} has {held} {kind} plugin{'' if held == 1 else 's'}")
        raise ctx.fail(where + ("slot",), problem, "a slot the group fills")
    if len({p.name for p in plugins}) > 1:
        raise ctx.fail(where + ("team",), f"the team's groups run different {slot} plugins "
                       f"({', '.join(sorted({p.name for p in plugins}))})", "one group at a time, with 'entity'")
    info = registry.find(kind, plugins[0].name).param(name)
    tunable = [p.name for p in registry.find(kind, plugins[0].name).params if p.tunable]
    if info is None or not info.tunable:
        problem = "is not tunable" if info else "does not exist"
        raise ctx.fail(where + ("param",), f"parameter '{name}' of {slot} plugin '{plugins[0].name}' {problem}",
                       "a tunable parameter: " + (", ".join(tunable) or "the plugin has none"),
                       options=tunable, value=name)
    lo = info.min if raw["min"] is None else raw["min"]
    hi = info.max if raw["max"] is None else raw["max"]
    for key, bound in (("min", lo), ("max", hi)):
        if not info.min <= bound <= info.max:
            raise ctx.fail(where + (key,), f"{bound:g} is outside the parameter's range",
                           f"a value in [{info.min:g}, {info.max:g}]")
    if lo > hi:
        raise ctx.fail(where + ("min",), f"min {lo:g} is above max {hi:g}", "min <= max")
    scale = info.scale if raw["scale"] is None else raw["scale"]
    if not scale > 0:
        raise ctx.fail(where + ("scale",), f"scale {scale:g} is not positive", "a number > 0")
    values = {plugin.params[name] for plugin in plugins}
    if len(values) > 1:
        raise ctx.fail(where + ("team",), f"the team's groups start from different values of '{name}' "
                       f"({', '.join(f'{v:g}' for v in sorted(values))})", "one group at a time, with 'entity'")
    start = values.pop()
    if not lo <= start <= hi:
        raise ctx.fail(where + ("min" if start < lo else "max",), f"the mission's value {start:g} of '{name}' is "
                       f"outside [{lo:g}, {hi:g}]", "bounds that hold the starting value")
    return GainSpec(raw["team"], raw["entity"], slot, name, float(lo), float(hi), float(scale), groups)
