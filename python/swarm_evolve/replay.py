"""Replays: the trajectory and events of one episode, saved as `.npz` (the format of
swarm_evolve.replay_format, described in docs/replay.md)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swarm_evolve import _core
from swarm_evolve.replay_format import COLLISION_KINDS, FORMAT_VERSION, typed

EVENT_TYPES = _core.EVENT_TYPES


def coalitions(teams) -> list[str]:
    """Each team's coalition: the names of the teams allied with it, directly or through an ally, joined
    with '+' in mission order ('blue+green'); a team without allies is its own ('red')."""
    names = [t.name for t in teams]
    root = list(range(len(names)))

    def find(i: int) -> int:
        while root[i] != i:
            i = root[i]
        return i

    for i, team in enumerate(teams):
        for ally in team.allies:
            if ally in names:
                root[find(names.index(ally))] = find(i)
    members = {}
    for i in range(len(names)):
        members.setdefault(find(i), []).append(names[i])
    return ["+".join(members[find(i)]) for i in range(len(names))]


def build_replay(mission, agent_team: list[int], agent_kind: list[str], raw: dict,
                 agent_group: list[int] | None = None) -> dict[str, np.ndarray]:
    """Turns the engine's recording into the replay arrays; with `agent_group`, also each agent's entity
    group (`group`, a name of `group_names`), for per-group legends, and with raw["score"] each team's
    running score. The arrays come out in the format's
    dtypes (replay_format.typed)."""
    team_names = [t.name for t in mission.teams]
    out = {
        "format_version": FORMAT_VERSION,
        "mission": mission.name,
        "dt": mission.run.dt,
        "t": raw["t"],
        "pos": raw["pos"],
        "vel": raw["vel"],
        "att": raw["att"],
        "alive": raw["alive"],
        "team": [team_names[t] for t in agent_team],
        "kind": agent_kind,
        "team_names": team_names,
        "team_colour": np.array([t.colour for t in mission.teams]).reshape(-1, 3),
        "team_base": np.array([t.base for t in mission.teams]).reshape(-1, 3),
        "team_base_radius": [t.base_radius for t in mission.teams],
        "team_coalition": coalitions(mission.teams),
    }
    if "score" in raw:  # the engine's recorder has it; a recording made step by step from Python may not
        out["score"] = raw["score"]
    if agent_group is not None:
        group_names = [e.name for e in mission.entities]
        out["group"] = [group_names[g] for g in agent_group]
        out["group_names"] = group_names
    by_type = {name: [] for name in EVENT_TYPES}
    for code, time, a, b, team, hit in raw["events"]:
        by_type[EVENT_TYPES[code]].append((time, a, b, team, hit))

    def column(rows, i):
        return [r[i] for r in rows]

    shots = by_type["shot"]
    out.update(shot_t=column(shots, 0), shot_shooter=column(shots, 1), shot_target=column(shots, 2),
               shot_hit=column(shots, 4))
    kills = by_type["kill"]
    out.update(kill_t=column(kills, 0), kill_killer=column(kills, 1), kill_victim=column(kills, 2))
    collisions = sorted(by_type["ground_collision"] + by_type["midair_collision"], key=lambda r: r[0])
    ground, midair = COLLISION_KINDS
    out.update(collision_t=column(collisions, 0), collision_a=column(collisions, 1),
               collision_b=column(collisions, 2), collision_kind=[ground if r[2] < 0 else midair for r in collisions])
    hits = by_type["base_hit"]
    out.update(base_hit_t=column(hits, 0), base_hit_agent=column(hits, 1), base_hit_team=column(hits, 3))
    return typed(out)


def save_replay(path: str | Path, replay: dict[str, np.ndarray]) -> None:
    np.savez_compressed(path, **replay)
