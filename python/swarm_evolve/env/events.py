"""One step's engine events, counted per agent: what the env's infos report and the `agent` reward credits."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from swarm_evolve import _core

_CODE = {name: code for code, name in enumerate(_core.EVENT_TYPES)}
SHOT, KILL, GROUND, MIDAIR, BASE_HIT = (_CODE[n] for n in ("shot", "kill", "ground_collision", "midair_collision",
                                                            "base_hit"))

# Why an agent left the episode, by the event that removed it, as the integer code the infos carry (0 while
# alive); an agent removed with no event had a non-finite state (the engine's nonfinite stage).
DEATH_CAUSES = ("alive", "killed", "ground_collision", "midair_collision", "base_hit", "nonfinite")
_KILLED, _GROUND, _MIDAIR, _BASE, _NONFINITE = range(1, 6)


@dataclass(frozen=True)
class StepEvents:
    """Per agent row (every agent of the mission): this step's counts, and the death code into DEATH_CAUSES."""

    shots: np.ndarray
    hits: np.ndarray
    kills: np.ndarray
    base_hits: np.ndarray
    collisions: np.ndarray  # own ground and mid-air collisions, as the score's collision term counts them
    death: np.ndarray

    @classmethod
    def count(cls, events: list, n_agent: int, died: np.ndarray) -> "StepEvents":
        """`events`: the engine's (type, time, a, b, team, hit) tuples of one step; `died`: the rows alive
        before the step and not after it."""
        if not events and not died.any():  # most steps: nothing happened
            zeros = np.zeros(n_agent, dtype=np.int64)
            return cls(zeros, zeros, zeros, zeros, zeros, zeros)
        if events:
            table = np.asarray(events, dtype=np.float64)
            kind, a, b, hit = table[:, 0].astype(int), table[:, 2].astype(int), table[:, 3].astype(int), table[:, 5]
        else:
            kind = a = b = hit = np.zeros(0, dtype=int)

        def per_agent(mask, rows):
            return np.bincount(rows[mask], minlength=n_agent)

        shot = kind == SHOT
        midair = kind == MIDAIR
        death = np.where(died, _NONFINITE, 0)
        # Later assignments win: a kill is the cause even if the victim also hit the ground that step.
        death[a[kind == GROUND]] = _GROUND
        death[a[midair]] = _MIDAIR
        death[b[midair]] = _MIDAIR
        death[a[kind == BASE_HIT]] = _BASE
        death[b[kind == KILL]] = _KILLED
        return cls(
            shots=per_agent(shot, a),
            hits=per_agent(shot & (hit != 0), a),
            kills=per_agent(kind == KILL, a),
            base_hits=per_agent(kind == BASE_HIT, a),
            collisions=per_agent(kind == GROUND, a) + per_agent(midair, a) + per_agent(midair, b),
            death=np.where(died, death, 0),
        )

    def add(self, later: "StepEvents") -> "StepEvents":
        """The counts of this step and a later one together (an env step of several engine steps); an agent
        dies once, so its death is whichever step's is set."""
        return StepEvents(self.shots + later.shots, self.hits + later.hits, self.kills + later.kills,
                          self.base_hits + later.base_hits, self.collisions + later.collisions,
                          np.where(later.death != 0, later.death, self.death))
