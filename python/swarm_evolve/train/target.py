"""What a solo run trains and who scores it: the mission's `optimize` section, or one policy network."""

from __future__ import annotations

from dataclasses import dataclass

from swarm_evolve.layout import Layout, mission_layout, policy_layout
from swarm_evolve.sim import PolicyInfo, Simulator
from swarm_evolve.train.config import TrainConfig, TrainError


@dataclass(frozen=True)
class Target:
    """What is optimized and who scores it: a layout, the team whose score is the fitness, and the policy
    network when the layout is that network alone (its best and latest means are then policy files)."""

    layout: Layout
    team: str
    network: PolicyInfo | None


def choose_target(sim: Simulator, config: TrainConfig) -> Target:
    """The mission's `optimize` section when it has one; otherwise one policy network, as --policy says."""
    if sim.mission.optimize is not None:
        return _optimize_target(sim, config)
    info, team = _choose_policy(sim, config)
    return Target(policy_layout(sim, info.name), team, info)


def _optimize_target(sim: Simulator, config: TrainConfig) -> Target:
    optimize = sim.mission.optimize
    if config.policy:
        raise TrainError(f"policy: the optimize section of {sim.mission.source} declares what is trained; "
                         f"drop --policy")
    if optimize.team and config.team and config.team != optimize.team:
        raise TrainError(f"team: '{config.team}' differs from the optimize section's team '{optimize.team}'")
    team = optimize.team or config.team
    if not team:
        teams = sorted({t for w in optimize.weights for t in sim.policies[w.policy].teams})
        if len(teams) != 1:
            raise TrainError(f"the optimize section of {sim.mission.source} trains networks run by "
                             f"{', '.join(teams) or 'no team'}; name whose score is the fitness with its "
                             f"'team' key or --team")
        team = teams[0]
    layout = mission_layout(sim)
    # A policy file holds one network: the layout must be one shared network, not its per-agent copies.
    first = optimize.weights[0]
    alone = layout.names == (first.policy,) and first.copies == "shared"
    network = sim.policies[first.policy] if alone else None
    return Target(layout, team, network)


def _choose_policy(sim: Simulator, config: TrainConfig) -> tuple[PolicyInfo, str]:
    policies = sim.policies
    if not policies:
        raise TrainError(f"mission {sim.mission.name} has no trainable policy: no entity group runs the "
                         f"'neural' autonomy")
    if config.policy:
        if config.policy not in policies:
            raise TrainError(f"policy: mission has no policy '{config.policy}'; expected one of {', '.join(policies)}")
        info = policies[config.policy]
    elif len(policies) == 1:
        info = next(iter(policies.values()))
    else:
        raise TrainError(f"mission {sim.mission.name} has several policies ({', '.join(policies)}); "
                         f"choose one with --policy")
    if config.team:
        if config.team not in info.teams:
            raise TrainError(f"team: '{config.team}' does not run policy '{info.name}'; "
                             f"expected one of {', '.join(info.teams)}")
        team = config.team
    elif len(info.teams) == 1:
        team = info.teams[0]
    else:
        raise TrainError(f"policy '{info.name}' is run by teams {', '.join(info.teams)}; choose whose score "
                         f"is the fitness with --team")
    return info, team
