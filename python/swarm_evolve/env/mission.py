"""The env's mission: the given one, with every entity of a controlled team flown by the `external` autonomy."""

from __future__ import annotations

import dataclasses

from swarm_evolve import registry
from swarm_evolve.mission import MissionSpec, PluginSpec


def check_teams(mission: MissionSpec, controlled) -> tuple[str, ...]:
    """The controlled team names, in the mission's team order; raises ValueError naming the teams there are."""
    if isinstance(controlled, str):
        controlled = (controlled,)
    names = [t.name for t in mission.teams]
    controlled = tuple(controlled)
    for team in controlled:
        if team not in names:
            raise ValueError(f"controlled team '{team}' is not in mission {mission.name}; expected some of "
                             f"{', '.join(names)}")
        if not any(e.team == team for e in mission.entities):
            raise ValueError(f"controlled team '{team}' has no entities in mission {mission.name}")
    if not controlled:
        raise ValueError(f"controlled names no team; expected some of {', '.join(names)}")
    return tuple(n for n in names if n in controlled)


def with_external(mission: MissionSpec, controlled: tuple[str, ...]) -> MissionSpec:
    """Rewrites each controlled entity's autonomy to `external` with policy outputs as input.

    A `neural` entity's parameters (its output mapping, sensor range, auto fire) carry over, so an action
    means exactly what the same network output means to the entity as written. Other autonomies' parameters
    do not: a defender's `speed` is not the mapping's."""
    info = registry.find("autonomy", "external")
    entities = []
    for entity in mission.entities:
        if entity.team in controlled:
            params = {p.name: p.default_value for p in info.params}
            if entity.autonomy.name in ("neural", "external"):
                params.update({k: v for k, v in entity.autonomy.params.items() if k in params})
            params["input"] = "policy_outputs"
            entity = dataclasses.replace(entity, autonomy=PluginSpec("external", params))
        entities.append(entity)
    return dataclasses.replace(mission, entities=tuple(entities))
