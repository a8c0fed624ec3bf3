"""Layouts from a compiled mission: today's single policy block, or what the `optimize` section declares.

Network copies per team or per entity group are separate networks of the compiled mission: each copy
becomes a policy of its own (`attack@blue`, `attack@2`) and its groups are pointed at it, so the engine
runs them as it runs any two policies. Copies per agent are one network of the compiled mission with a
copy count (one per agent that runs it, in row order): fifty networks of their own would cost fifty
packings and dispatches, where the engine runs the copies as one network, one product per layer and copy.
Every copy starts from the original network's initialisation.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from swarm_evolve.layout.blocks import Gain, GainBlock, GainTarget, WeightBlock
from swarm_evolve.layout.layout import Layout
from swarm_evolve.mission import MissionSpec, PolicySpec
from swarm_evolve.mission.optimize import GAINS_BLOCK, IMPLICIT_POLICY
from swarm_evolve.mission.spec import slot_plugin


def policy_layout(sim, policy: str) -> Layout:
    """Today's member: the weights of one policy network, nothing else (the vector is the policy's)."""
    return Layout((WeightBlock(policy, policy, np.asarray(sim.initial_params(policy))),), sim.mission)


def mission_layout(sim) -> Layout:
    """The member the mission's `optimize` section declares (the mission must have one)."""
    mission, optimize = sim.mission, sim.mission.optimize
    blocks, copies = [], {}  # copies: entity group -> the policy copy it runs
    per_agent = {}           # policy -> how many agents run it, each its own copy
    for weights in optimize.weights:
        initial = np.asarray(sim.initial_params(weights.policy))
        groups = [i for i, e in enumerate(mission.entities)
                  if e.autonomy.name == "neural" and (e.policy or IMPLICIT_POLICY) == weights.policy]
        if weights.copies == "shared":
            blocks.append(WeightBlock(weights.policy, weights.policy, initial))
            continue
        if weights.copies == "per_agent":
            per_agent[weights.policy] = sum(mission.entities[g].count for g in groups)
            blocks.append(WeightBlock(weights.policy, weights.policy, np.tile(initial, per_agent[weights.policy])))
            continue
        for group in groups:
            suffix = mission.entities[group].team if weights.copies == "per_team" else str(group)
            copies[group] = f"{weights.policy}@{suffix}"
        for name in dict.fromkeys(copies[g] for g in groups):  # in entity order, each copy once
            blocks.append(WeightBlock(name, name, initial))
    if optimize.gains:
        blocks.append(GainBlock(GAINS_BLOCK, tuple(_gain(mission, g) for g in optimize.gains)))
    return Layout(tuple(blocks), _per_agent(_split_copies(mission, sim.policies, copies), sim.policies, per_agent))


def training_layout(sim, policy: str) -> Layout:
    """What `swarm-evolve` trains: the optimize section's member when the mission has one, else `policy`."""
    return mission_layout(sim) if sim.mission.optimize is not None else policy_layout(sim, policy)


def _gain(mission: MissionSpec, spec) -> Gain:
    targets = tuple(GainTarget(e, spec.slot, spec.param) for e in spec.entities)
    where = spec.team if spec.team else f"entities[{spec.entity}]"
    initial = slot_plugin(mission.entities[spec.entities[0]], spec.slot).params[spec.param]
    return Gain(f"{where}.{spec.slot}.{spec.param}", targets, float(initial), spec.min, spec.max, spec.scale)


def _split_copies(mission: MissionSpec, policies: dict, copies: dict[int, str]) -> MissionSpec:
    if not copies:
        return mission
    declared = {p.name: p for p in mission.policies}  # the implicit default network is declared nowhere
    added = []
    for name in dict.fromkeys(copies.values()):
        source = name.rpartition("@")[0]
        if source in declared:  # a copy is its network renamed: same shape, activation and precision
            added.append(dataclasses.replace(declared[source], name=name))
        else:
            info = policies[source]
            added.append(PolicySpec(name=name, layers=info.layers, activation=info.activation))
    entities = tuple(dataclasses.replace(e, policy=copies[i]) if i in copies else e
                     for i, e in enumerate(mission.entities))
    return dataclasses.replace(mission, entities=entities, policies=mission.policies + tuple(added))


def _per_agent(mission: MissionSpec, policies: dict, counts: dict[str, int]) -> MissionSpec:
    """The mission with each per-agent policy compiled as that many copies (the implicit default, too)."""
    if not counts:
        return mission
    declared = {p.name for p in mission.policies}
    specs = [dataclasses.replace(p, copies=counts[p.name]) if p.name in counts else p for p in mission.policies]
    for name in sorted(counts.keys() - declared):  # IMPLICIT_POLICY: the engine adds it, so give its shape here
        info = policies[name]
        specs.append(PolicySpec(name=name, layers=info.layers, activation=info.activation, copies=counts[name]))
    return dataclasses.replace(mission, policies=tuple(specs))
