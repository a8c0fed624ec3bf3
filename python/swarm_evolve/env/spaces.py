"""The env's observation and state spaces: their bounds, and the global state a centralised critic reads.

Bounds are finite everywhere. The engine keeps every state finite (an agent whose state stops being
finite is removed: the nonfinite stage), so every observation is a finite float32. Angles over π lie in
[-1, 1]: yaw is wrapped to [-π, π), and every motion model reports roll within [-π, π] and pitch within
[-π/2, π/2] (Euler angles from a quaternion, or clamped). Positions, velocities and distances have no bound
the engine enforces (an agent may fly as far and, under its motion model, as fast as it likes), so their
bound is the largest finite float32, which is as much as a float32 observation can say."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from swarm_evolve import _core

BIG = float(np.finfo(np.float32).max)

# docs/observations.md's layout: own roll, pitch, yaw, then each ally slot's roll, pitch and relative yaw.
_OWN_ANGLES = (3, 4, 5)
_ALLY_SLOTS, _ALLY_OFFSET, _ALLY_WIDTH = 5, 17, 10
_ALLY_ANGLES = tuple(_ALLY_OFFSET + _ALLY_WIDTH * s + k for s in range(_ALLY_SLOTS) for k in (4, 5, 6))

# The global state, per agent row of the mission (every team, engine order), then the episode's clock.
STATE_FIELDS = ("alive", "x", "y", "z", "vx", "vy", "vz", "roll", "pitch", "yaw")
POSITION_SCALE, VELOCITY_SCALE = 100.0, 10.0  # the observations' scales P and V (docs/observations.md)


def observation_space(obs_size: int) -> spaces.Box:
    if obs_size != _core.OBS_SIZE:  # the layout above is the engine's only one
        raise ValueError(f"observation size {obs_size}, but the bounds know the layout of {_core.OBS_SIZE}")
    low = np.full(obs_size, -BIG, dtype=np.float32)
    angles = list(_OWN_ANGLES + _ALLY_ANGLES)
    low[angles] = -1.0
    return spaces.Box(low, -low, dtype=np.float32)


def state_space(n_agent: int) -> spaces.Box:
    width = len(STATE_FIELDS)
    low = np.full((n_agent, width), -BIG, dtype=np.float32)
    low[:, 0] = 0.0  # alive
    low[:, 7:] = -1.0  # angles / π
    high = -low
    high[:, 0] = 1.0
    clock_low, clock_high = np.zeros(1, np.float32), np.ones(1, np.float32)
    return spaces.Box(np.concatenate([low.ravel(), clock_low]), np.concatenate([high.ravel(), clock_high]),
                      dtype=np.float32)


def state(episode, max_steps: int) -> np.ndarray:
    """Per agent row: alive (1 or 0), position / P and velocity / V (world frame, ENU), roll, pitch and
    wrapped yaw / π; a removed agent's row is zeros. Last: the fraction of the episode's steps done."""
    alive = episode.alive
    att = episode.att.copy()
    att[:, 2] = (att[:, 2] + np.pi) % (2 * np.pi) - np.pi
    rows = np.hstack([alive[:, None].astype(np.float64), episode.pos / POSITION_SCALE,
                      episode.vel / VELOCITY_SCALE, att / np.pi])
    rows[~alive] = 0.0
    return np.append(rows.ravel(), min(1.0, episode.steps / max_steps)).astype(np.float32)
