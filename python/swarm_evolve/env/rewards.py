"""Rewards: each step's change in the score J, given to the whole team or credited to the agents that made it.

J counts from 0 before the first step, so the rewards of an episode sum to the team's final score (the
metric's J at the end, as `swarm-run` reports it)."""

from __future__ import annotations

import numpy as np

from swarm_evolve.env.events import StepEvents

MODES = ("team", "agent")


class TeamReward:
    """Every agent of a team gets the change in its team's J."""

    def __init__(self, mission, model):
        self._team = np.asarray(model.agent_team)
        self._previous = np.zeros(len(mission.teams))

    def reset(self) -> None:
        self._previous[:] = 0.0

    def step(self, scores: np.ndarray, pos, alive, events: StepEvents) -> np.ndarray:
        """Per agent row: its team's J now (`scores`, per team) minus J a step ago."""
        change = scores - self._previous
        self._previous = scores.copy()
        return change[self._team]


class AgentReward:
    """combat_score's J split by who earned it: an agent's kills and base hits, its own collisions, and the
    change in its own distance term (which it loses from J when it dies). A team's agents' rewards sum to
    the team's change in J."""

    def __init__(self, mission, model):
        if mission.score.name != "combat_score":
            raise ValueError(f"reward='agent' splits the combat_score metric, but mission {mission.name} scores "
                             f"with '{mission.score.name}'; use reward='team'")
        w = mission.score.params
        self._kill, self._base_hit = w["kill"], w["base_hit"]
        self._distance, self._collision = w["distance"], w["collision"]
        team = np.asarray(model.agent_team)
        bases = np.array([t.base for t in mission.teams], dtype=np.float64)
        # Per team: its agent rows and the enemy bases (every other team's) it measures distance to.
        self._by_team = [(np.flatnonzero(team == t), np.delete(bases, t, axis=0)) for t in range(len(bases))]
        self._previous = np.zeros(model.n_agent)

    def reset(self) -> None:
        self._previous[:] = 0.0

    def step(self, scores, pos: np.ndarray, alive: np.ndarray, events: StepEvents) -> np.ndarray:
        term = np.zeros_like(self._previous)
        for rows, enemy_bases in self._by_team:
            if len(enemy_bases):
                gap = np.linalg.norm(pos[rows, None, :] - enemy_bases[None, :, :], axis=2).min(axis=1)
                term[rows] = np.where(alive[rows], -self._distance * gap, 0.0)
        change = term - self._previous
        self._previous = term
        return (change + self._kill * events.kills + self._base_hit * events.base_hits
                - self._collision * events.collisions)


def make(mode: str, mission, model):
    if mode == "team":
        return TeamReward(mission, model)
    if mode == "agent":
        return AgentReward(mission, model)
    raise ValueError(f"reward must be one of {', '.join(repr(m) for m in MODES)}, got {mode!r}")
