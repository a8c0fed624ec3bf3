"""Behaviour characterisations (BCs) of episodes, for the novelty-seeking optimizers (optim/novelty.py).

A BC is a short vector that says what a member did rather than how well: novelty is a distance between BCs
(Conti et al. 2018, Sec. 2.2), so each entry is scaled to a comparable range, about 0 to 1. A count is
taken per agent of the controlled team (its size being its survivors plus its losses). A member's BC is the
mean over its episodes.

- ``position`` (the default): where the team ended, then how the episode went. The team's mean final
  position (the engine's final_x, final_y: its agents that entered, a lost one where it was removed) in the
  horizontal frame of its own base B and the enemy base E nearest to B, with D = |E - B| and u = (E - B) / D:

      progress = (P - B) . u / D      0 at the own base, 1 at the enemy base
      offset   = (P - B) . u⊥ / D     u⊥ = u turned 90° anticlockwise: left of the line B -> E is positive

  then ``outcome``'s three counts. The final position is the BC of the maze robot in Lehman & Stanley
  ("Abandoning Objectives: Evolution Through the Search for Novelty Alone", Evolutionary Computation 19(2),
  2011) and of the humanoid and the maze agent in Conti et al. 2018 (their final x y); the counts tell apart
  episodes that end in the same place, an attack that hit the base from one shot down beside it. The frame makes the BC the same for either side of a
  mission and for any base distance. It needs an enemy base away from the own one (base_frame says why not).
- ``outcome``: base hits, kills and losses per agent: for swarm combat, whether the team attacked the base,
  fought the defenders or was destroyed, the three ways an episode goes.
- ``engagement``: ``outcome`` plus shots, hits, ground and mid-air collisions per agent: how it fought, too.

A mission's ``optimize.behaviour`` names one; ``--option behaviour=NAME`` overrides it (docs/training.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

COUNTS = ("base_hits", "kills", "losses")
BEHAVIOURS: dict[str, tuple[str, ...]] = {  # each BC's entries, in order
    "position": ("progress", "offset", *COUNTS),
    "outcome": COUNTS,
    "engagement": (*COUNTS, "shots", "hits", "ground_collisions", "midair_collisions"),
}
DEFAULT_BEHAVIOUR = "position"
FRAMED = ("position",)  # the BCs that need a BaseFrame


@dataclass(frozen=True)
class BaseFrame:
    """The horizontal frame of a team's own base and the nearest enemy base (``position``'s progress, offset)."""

    origin: tuple[float, float]  # the own base B, x y, m
    along: tuple[float, float]   # u, the unit vector from B to the enemy base E
    distance: float              # D = |E - B| > 0, m

    def coordinates(self, x: float, y: float) -> tuple[float, float]:
        """(progress, offset) of the point (x, y): its components along u and u⊥, over D."""
        dx, dy = x - self.origin[0], y - self.origin[1]
        ux, uy = self.along
        return (dx * ux + dy * uy) / self.distance, (dy * ux - dx * uy) / self.distance


def check_behaviour(name: object) -> str:
    if name not in BEHAVIOURS:
        raise ValueError(f"behaviour must be one of {', '.join(BEHAVIOURS)}, got {name!r}")
    return str(name)


def base_frame(mission, team: str) -> BaseFrame:
    """The frame of `team`'s base and the enemy base nearest to it horizontally (the first in the mission's
    order among equals); ValueError saying why where there is none: every other team is an ally, or the
    nearest enemy base stands (horizontally) at the team's own."""
    teams = {t.name: t for t in mission.teams}
    own = teams[team]
    allied = {(t.name, a) for t in mission.teams for a in t.allies}
    enemies = [t for t in mission.teams if t.name != team and (team, t.name) not in allied
               and (t.name, team) not in allied]
    if not enemies:
        raise ValueError(f"behaviour 'position' needs an enemy base, and every other team is an ally of '{team}'")
    bx, by = float(own.base[0]), float(own.base[1])
    nearest = min(enemies, key=lambda t: (float(t.base[0]) - bx) ** 2 + (float(t.base[1]) - by) ** 2)
    dx, dy = float(nearest.base[0]) - bx, float(nearest.base[1]) - by
    distance = float(np.hypot(dx, dy))
    if distance == 0.0:
        raise ValueError(f"behaviour 'position' measures progress from team '{team}''s base to the nearest enemy "
                         f"base, and team '{nearest.name}''s base is at the same x y")
    return BaseFrame((bx, by), (dx / distance, dy / distance), distance)


def episode_behaviour(name: str, stats: dict, frame: BaseFrame | None = None) -> np.ndarray:
    """One episode's BC from its team statistics ({statistic: value}, as SampleResult.stats holds them);
    `frame` for ``position``."""
    size = max(int(stats["survivors"]) + int(stats["losses"]), 1)
    keys = BEHAVIOURS[name]
    head = ()
    if name in FRAMED:
        if frame is None:
            raise ValueError(f"behaviour '{name}' needs the team's base frame (base_frame)")
        head = frame.coordinates(float(stats["final_x"]), float(stats["final_y"]))
    counts = [stats[key] / size for key in keys[len(head):]]
    return np.array([*head, *counts], dtype=np.float64)


def behaviour_matrix(name: str, results: list, team: str, frame: BaseFrame | None = None) -> np.ndarray:
    """(N, d): each sample's BC, the mean over its episodes; a NaN row for a sample a deadline skipped (None)."""
    rows = np.full((len(results), len(BEHAVIOURS[name])), np.nan)
    for i, result in enumerate(results):
        if result is not None:
            rows[i] = np.mean([episode_behaviour(name, episode[team], frame) for episode in result.stats], axis=0)
    return rows
