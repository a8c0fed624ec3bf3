"""A mission with some plugin parameters replaced: how a member's gains reach the engine.

The compiled Model is immutable, so a member whose gains differ from the mission's runs on a mission
rebuilt with its values and compiled anew (the evaluator caches those compilations by the gains' bytes).
"""

from __future__ import annotations

import dataclasses

from swarm_evolve.layout.blocks import GainTarget
from swarm_evolve.mission import MissionSpec


def with_gains(mission: MissionSpec, values: dict[GainTarget, float]) -> MissionSpec:
    entities = list(mission.entities)
    for target, value in values.items():
        entity = entities[target.entity]
        plugin = getattr(entity, target.slot)
        plugin = dataclasses.replace(plugin, params={**plugin.params, target.param: value})
        entities[target.entity] = dataclasses.replace(entity, **{target.slot: plugin})
    return dataclasses.replace(mission, entities=tuple(entities))
