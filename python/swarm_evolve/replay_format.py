"""The replay file's format (format_version 1): its keys, their dtypes and shapes, the one definition that
its writer (swarm_evolve.replay.build_replay) and its reader (swarm_evolve.viz.replay) share. docs/replay.md
describes each key, and a test checks that its table names every key here.

Written with np.savez_compressed, one array per key; readers ignore keys they do not know, so a writer may
add an optional key without a new version.
"""

from __future__ import annotations

from typing import Any, Mapping

import numpy as np

FORMAT_VERSION = 1

# dtype class -> (the dtype the writer stores, its name in messages).
FILE_DTYPES = {
    "float": (np.float64, "float64"),
    "int": (np.int32, "int32"),
    "bool": (np.bool_, "bool"),
    "str": (np.str_, "unicode string"),
    "uint8": (np.uint8, "uint8"),
}

# key -> (dtype class, shape). A named dimension is bound by the first key that has it (the order below),
# and every later key must agree with it. Each event family has its own length.
SCHEMA: dict[str, tuple[str, tuple[str | int, ...]]] = {
    "t": ("float", ("T",)),
    "pos": ("float", ("T", "N", 3)),
    "vel": ("float", ("T", "N", 3)),
    "att": ("float", ("T", "N", 3)),
    "alive": ("bool", ("T", "N")),
    "team": ("str", ("N",)),
    "kind": ("str", ("N",)),
    "team_names": ("str", ("M",)),
    "team_colour": ("uint8", ("M", 3)),
    "team_base": ("float", ("M", 3)),
    "team_base_radius": ("float", ("M",)),
    "shot_t": ("float", ("E_shot",)),
    "shot_shooter": ("int", ("E_shot",)),
    "shot_target": ("int", ("E_shot",)),
    "shot_hit": ("bool", ("E_shot",)),
    "kill_t": ("float", ("E_kill",)),
    "kill_killer": ("int", ("E_kill",)),
    "kill_victim": ("int", ("E_kill",)),
    "collision_t": ("float", ("E_collision",)),
    "collision_a": ("int", ("E_collision",)),
    "collision_b": ("int", ("E_collision",)),
    "collision_kind": ("str", ("E_collision",)),
    "base_hit_t": ("float", ("E_base_hit",)),
    "base_hit_agent": ("int", ("E_base_hit",)),
    "base_hit_team": ("int", ("E_base_hit",)),
    "mission": ("str", ()),
    "dt": ("float", ()),
    "format_version": ("int", ()),
}

# Keys a replay may hold, checked when present: each agent's entity group and the groups' names (written
# together, since per-group statistics), and each team's running score by the mission's metric, had the
# episode ended at that step (its last row is the episode's result); each team's coalition, the names of it
# and its allies joined with '+' (replay.coalitions; a replay without it gives each team its own).
OPTIONAL: dict[str, tuple[str, tuple[str | int, ...]]] = {
    "group": ("str", ("N",)),
    "group_names": ("str", ("G",)),
    "score": ("float", ("T", "M")),
    "team_coalition": ("str", ("M",)),
}
TOGETHER = (("group", "group_names"),)  # read only when all of them are there

# Index keys and the half-open range [low, count of dimension) their values must lie in.
INDEX_RANGES = {
    "shot_shooter": (0, "N"),
    "shot_target": (0, "N"),
    "kill_killer": (0, "N"),
    "kill_victim": (0, "N"),
    "collision_a": (0, "N"),
    "collision_b": (-1, "N"),  # -1 marks a ground collision
    "base_hit_agent": (0, "N"),
    "base_hit_team": (0, "M"),
}

# collision_kind's values: a collision with the ground (collision_b = -1) or between two agents.
COLLISION_KINDS = ("ground", "midair")


def typed(arrays: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """A writer's arrays in the file's dtypes and the format's key order. Every key of SCHEMA is required;
    a key neither SCHEMA nor OPTIONAL defines is a ValueError, so a writer cannot drift from the reader."""
    unknown = sorted(set(arrays) - set(SCHEMA) - set(OPTIONAL))
    if unknown:
        raise ValueError(f"replay keys {unknown} are not in the replay format (swarm_evolve.replay_format)")
    missing = [key for key in SCHEMA if key not in arrays]
    if missing:
        raise ValueError(f"replay keys {missing} are missing; the replay format requires them")
    return {key: np.asarray(arrays[key], dtype=FILE_DTYPES[dtype_class][0])
            for key, (dtype_class, _) in {**SCHEMA, **OPTIONAL}.items() if key in arrays}
