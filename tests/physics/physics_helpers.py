"""Helpers for the physics tests: run one of the small missions in tests/physics/missions with overrides
and hand back the episode and the replay arrays of its first agent. (A module of its own, not conftest:
the test folders each have a conftest.py, and a plain `import conftest` could find another folder's.)"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

import swarm_evolve

MISSIONS = Path(__file__).resolve().parent / "missions"
G = 9.81


@dataclass
class Flight:
    result: swarm_evolve.sim.EpisodeResult
    t: np.ndarray    # (T,)
    pos: np.ndarray  # (T, 3) ENU, agent 0
    vel: np.ndarray  # (T, 3)
    att: np.ndarray  # (T, 3) roll, pitch, yaw
    replay: dict

    @property
    def speed(self) -> np.ndarray:
        return np.linalg.norm(self.vel, axis=1)

    @property
    def course(self) -> np.ndarray:
        return np.arctan2(self.vel[:, 1], self.vel[:, 0])


def fly(mission: str, *overrides: str, seed: int | None = None) -> Flight:
    result = swarm_evolve.Simulator(MISSIONS / mission, list(overrides)).run(seed=seed, record=True)
    rp = result.replay
    return Flight(result, rp["t"], rp["pos"][:, 0], rp["vel"][:, 0], rp["att"][:, 0], rp)


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi
