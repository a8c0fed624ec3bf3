"""Checks on a schema-valid mission that catch what would wreck a run while passing silently: errors
(located like every other MissionError) and warnings (legal, but likely not what was meant).

Errors: a policy on an entity whose autonomy runs no network; a neural entity without a policy when
policies are defined (it would get the hidden default network); a policy block no entity runs; a spawn
box reaching below the ground; a min_spacing the spawn box cannot fit; a follow leader that does not
exist. Warnings: a team that can neither shoot nor hit a base, or has no enemy; an end condition that
cannot trigger; a spawn wave due after the episode's end; a neural entity on the default network.
"""

from __future__ import annotations

import math

from swarm_evolve.mission.limits import DEFAULT_POLICY_LAYERS, POLICY_AUTONOMY

# `external` takes a policy's outputs from outside code (swarm_evolve.Episode, swarm_evolve.env), which runs the network
# the entity names: its `policy` is a use, not ignored.
POLICY_USERS = (POLICY_AUTONOMY, "external")
GROUND = "ground_collision"  # the interaction that kills agents at z <= their radius
BASE_HITS = "base_collision"


def check_mission(ctx, spec) -> tuple[str, ...]:
    """Raises ctx.fail(...) for the first error; returns the warnings, each located."""
    warnings: list[str] = []
    _check_policies(ctx, spec, warnings)
    for i, entity in enumerate(spec.entities):
        _check_spawn(ctx, spec, i, entity, warnings)
        _check_leader(ctx, spec, i, entity)
    _check_teams(ctx, spec, warnings)
    return tuple(warnings)


def _check_policies(ctx, spec, warnings: list[str]) -> None:
    names = [p.name for p in spec.policies]
    for i, e in enumerate(spec.entities):
        neural = e.autonomy.name == POLICY_AUTONOMY
        if e.policy and e.autonomy.name not in POLICY_USERS:
            raise ctx.fail(("entities", i, "policy"), f"policy '{e.policy}' on an entity whose autonomy "
                           f"'{e.autonomy.name}' runs no network, so it would be ignored",
                           f"a policy only on entities with autonomy {' or '.join(POLICY_USERS)}; remove the key")
        if neural and not e.policy:
            if names:
                raise ctx.fail(("entities", i), "neural entity without 'policy' would run a hidden default "
                               "network beside the mission's policies", "policy: one of " + ", ".join(names))
            shape = "-".join(map(str, DEFAULT_POLICY_LAYERS))
            warnings.append(ctx.warn(("entities", i, "autonomy"), f"neural entity without 'policy' runs the "
                                     f"default network ({shape} tanh)", "declare it under 'policies' to name it"))
    used = {e.policy for e in spec.entities if e.policy}
    for i, p in enumerate(spec.policies):
        if p.name not in used:
            raise ctx.fail(("policies", i, "name"), f"policy '{p.name}' is run by no entity",
                           f"an entity with autonomy {' or '.join(POLICY_USERS)} and policy '{p.name}', or no such block")


def _check_spawn(ctx, spec, i: int, e, warnings: list[str]) -> None:
    z_lo = e.spawn.z[0]
    ground = any(x.name == GROUND for x in spec.interactions)
    if z_lo < 0 or (ground and z_lo <= 0):
        raise ctx.fail(("entities", i, "spawn", "z"), f"spawn box reaches z = {z_lo:g} m, "
                       f"{'at or below' if ground else 'below'} the ground"
                       + (f": agents there die in the first step ({GROUND})" if ground else ""),
                       "a lower bound above 0 m, clear of the vehicle's radius")
    if e.count > 1 and e.min_spacing > 0:
        fits = max_spaced(e.spawn, e.min_spacing)
        if e.count > fits:
            raise ctx.fail(("entities", i, "min_spacing"), f"{e.count} agents {e.min_spacing:g} m apart cannot "
                           f"fit the spawn box (at most {fits:.0f})",
                           "a larger spawn box, fewer agents or a smaller min_spacing")
    due = e.enter_time + (max(e.count - 1, 0) / e.enter_rate if e.enter_rate > 0 else 0.0)
    if e.count and due > spec.run.duration:
        late = "every agent" if e.enter_time > spec.run.duration else "its last agents"
        warnings.append(ctx.warn(("entities", i, "enter_time"), f"the wave's {late} would enter at "
                                 f"{due:g} s, after the episode ends at run.duration {spec.run.duration:g} s",
                                 "an earlier enter_time or a higher enter_rate"))


def max_spaced(spawn, spacing: float) -> float:
    """An upper bound on how many points at least `spacing` apart fit the box: balls of radius spacing / 2
    about them are disjoint and lie in the box grown by spacing / 2 on every side, so their count is at
    most that volume over one ball's, in the box's own dimension (its axes of non-zero width)."""
    widths = [hi - lo for lo, hi in (spawn.x, spawn.y, spawn.z) if hi > lo]
    dim = len(widths)
    ball = math.pi ** (dim / 2) / math.gamma(dim / 2 + 1) * (spacing / 2) ** dim
    if ball == 0.0:  # a spacing so small that its ball's volume underflows bounds no count
        return math.inf
    bound = math.prod(w + spacing for w in widths) / ball * (1 + 1e-9)  # exact fits stay fits
    return math.floor(bound) if math.isfinite(bound) else math.inf


def _check_leader(ctx, spec, i: int, e) -> None:
    if e.autonomy.name != "follow":
        return
    group, n = e.autonomy.params["leader_group"], len(spec.entities)
    if group >= n:
        raise ctx.fail(("entities", i, "autonomy", "leader_group"), f"entity group {group} does not exist",
                       f"an index into entities, 0 to {n - 1}, or -1 for the own group")
    leader = spec.entities[i if group < 0 else group]
    if e.autonomy.params["leader"] == "agent" and e.autonomy.params["leader_index"] >= leader.count:
        raise ctx.fail(("entities", i, "autonomy", "leader_index"), f"agent {e.autonomy.params['leader_index']} "
                       f"of a group of {leader.count}", f"an index below {leader.count}")


def _check_teams(ctx, spec, warnings: list[str]) -> None:
    allied = {(t.name, a) for t in spec.teams for a in t.allies}
    allied |= {(b, a) for a, b in allied}
    with_agents = {e.team for e in spec.entities if e.count > 0}
    base_hits = any(x.name == BASE_HITS for x in spec.interactions)
    for i, team in enumerate(spec.teams):
        if team.name not in with_agents:
            continue
        enemies = [t for t in spec.teams if t.name != team.name and (team.name, t.name) not in allied]
        armed = any(e.weapon is not None for e in spec.entities if e.team == team.name and e.count > 0)
        if not enemies:
            warnings.append(ctx.warn(("teams", i), f"team '{team.name}' has no enemy: every other team is its ally",
                                     "fewer allies, or another team"))
        elif not armed and not (base_hits and any(t.base_radius > 0 for t in enemies)):
            warnings.append(ctx.warn(("teams", i), f"team '{team.name}' can neither shoot (no entity carries a "
                                     f"weapon) nor hit an enemy base (no {BASE_HITS} interaction or no base radius)",
                                     "arm an entity or add the base_collision interaction"))
    removes = spec.interactions or any(e.weapon is not None for e in spec.entities)
    if "team_eliminated" in spec.run.end_conditions and not removes:
        k = spec.run.end_conditions.index("team_eliminated")
        warnings.append(ctx.warn(("run", "end_conditions", k), "team_eliminated cannot trigger: no weapon and no "
                                 "interaction removes agents", "add weapons or interactions, or drop it"))
