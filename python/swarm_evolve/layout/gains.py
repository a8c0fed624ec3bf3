"""A mission with some plugin parameters replaced: the mission a member's gains describe, written out.

Training does not need it: the engine writes a member's gains into its episodes (`Simulator.rollout`'s
`gains`). swarm-run flies a member file on it, so that replays and dumps show the values flown.
"""

from __future__ import annotations

import dataclasses

from swarm_evolve.layout.blocks import GainTarget
from swarm_evolve.mission import MissionSpec
from swarm_evolve.mission.spec import slot_plugin, with_slot_plugin


def with_gains(mission: MissionSpec, values: dict[GainTarget, float]) -> MissionSpec:
    entities = list(mission.entities)
    for target, value in values.items():
        entity = entities[target.entity]
        plugin = slot_plugin(entity, target.slot)
        plugin = dataclasses.replace(plugin, params={**plugin.params, target.param: value})
        entities[target.entity] = with_slot_plugin(entity, target.slot, plugin)
    return dataclasses.replace(mission, entities=tuple(entities))
