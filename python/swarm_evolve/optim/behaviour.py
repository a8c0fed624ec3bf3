"""Behaviour characterisations (BCs) of episodes, for the novelty-seeking optimizers (optim/novelty.py).

A BC is a short vector that says what a member did rather than how well: novelty is a distance between BCs
(Conti et al. 2018, Sec. 2.2), so each entry is scaled to a comparable range, here a count per agent of the
controlled team (its size being its survivors plus its losses). A member's BC is the mean over its episodes.

- ``outcome`` (the default): base hits, kills and losses per agent: for swarm combat, whether the team
  attacked the base, fought the defenders or was destroyed, the three ways an episode goes.
- ``engagement``: ``outcome`` plus shots, hits, ground and mid-air collisions per agent: how it fought, too.

A team's final positions would also separate behaviours (the paper's maze BC is the final position); the
engine does not report them yet, so they are not offered.
"""

from __future__ import annotations

import numpy as np

BEHAVIOURS: dict[str, tuple[str, ...]] = {
    "outcome": ("base_hits", "kills", "losses"),
    "engagement": ("base_hits", "kills", "losses", "shots", "hits", "ground_collisions", "midair_collisions"),
}


def check_behaviour(name: object) -> str:
    if name not in BEHAVIOURS:
        raise ValueError(f"behaviour must be one of {', '.join(BEHAVIOURS)}, got {name!r}")
    return str(name)


def episode_behaviour(name: str, stats: dict) -> np.ndarray:
    """One episode's BC from its team statistics ({statistic: value}, as SampleResult.stats holds them)."""
    size = max(int(stats["survivors"]) + int(stats["losses"]), 1)
    return np.array([stats[key] for key in BEHAVIOURS[name]], dtype=np.float64) / size


def behaviour_matrix(name: str, results: list, team: str) -> np.ndarray:
    """(N, d): each sample's BC, the mean over its episodes; a NaN row for a sample a deadline skipped (None)."""
    rows = np.full((len(results), len(BEHAVIOURS[name])), np.nan)
    for i, result in enumerate(results):
        if result is not None:
            rows[i] = np.mean([episode_behaviour(name, episode[team]) for episode in result.stats], axis=0)
    return rows
