"""Batches of episodes as arrays: `Simulator.rollout({"blue": X}, seeds)` with X of shape (B, P), one row per
episode, and its results' scores as a (B,) array, so a population's fitness is one line:

    fitness = sim.rollout({"attack": pop.members()}, seeds).scores("blue")
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np


class Results(list):
    """The EpisodeResults of a rollout, in episode order, with their scores as arrays."""

    def scores(self, team: str) -> np.ndarray:
        """(B,) float64: each episode's score of `team`."""
        try:
            return np.array([result.teams[team].score for result in self], dtype=np.float64)
        except KeyError:
            teams = ", ".join(self[0].teams) if self else "none"
            raise KeyError(f"no team '{team}' in these episodes; expected one of {teams}") from None


def split_rows(members: Mapping, count: int) -> list[dict]:
    """{name: (B, P) array} as B member mappings {name: row b}; every array must have B = `count` rows."""
    arrays = {}
    for name, values in members.items():
        array = np.asarray(values)
        if array.ndim != 2 or array.shape[0] != count:
            raise ValueError(f"members['{name}'] has shape {array.shape}; expected (B, P) with B = {count}, "
                             f"one row per seed")
        arrays[name] = array
    return [{name: array[b] for name, array in arrays.items()} for b in range(count)]
