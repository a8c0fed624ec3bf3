"""Shared helpers for the policy tests: the test missions, a numpy reference MLP and observation."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

MISSIONS = Path(__file__).resolve().parent / "missions"
NEURAL_SMALL = MISSIONS / "neural_small.yaml"
THREE_AGENTS = MISSIONS / "three_agents.yaml"


def observe(sim, seed: int) -> np.ndarray:
    """The (obs_size, agents) observations right after reset(seed): zero columns for agents that do not observe."""
    return sim.episode(seed=seed).observe().T.copy()


def mission_tree(path: Path) -> dict:
    return yaml.safe_load(path.read_text())


def numpy_mlp(params: np.ndarray, layers, obs: np.ndarray, activation: str = "tanh") -> np.ndarray:
    """The network of docs/observations.md in float64: per layer W (out x in, row-major) then b; activation on every layer."""
    x = obs.astype(np.float64)
    offset = 0
    for n_in, n_out in zip(layers[:-1], layers[1:]):
        w = params[offset : offset + n_out * n_in].astype(np.float64).reshape(n_out, n_in)
        offset += n_out * n_in
        b = params[offset : offset + n_out].astype(np.float64)
        offset += n_out
        x = w @ x + b[:, None]
        x = {"tanh": np.tanh, "relu": lambda v: np.maximum(v, 0.0), "linear": lambda v: v}[activation](x)
    assert offset == params.size
    return x


def wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def reference_observation(i, pos, vel, att, team, bases, k=5, sensor_range=0.0):
    """An independent, brute-force version of docs/observations.md (obs_version 1) for agent i."""
    P, V, D = 100.0, 10.0, 1000.0
    yaw = att[i, 2]
    c, s = np.cos(yaw), np.sin(yaw)
    rot = np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])  # world -> heading frame
    out = np.zeros(102)
    out[0:3] = pos[i] / P
    out[3:5] = att[i, :2] / np.pi
    out[5] = wrap(yaw) / np.pi
    out[6:9] = rot @ vel[i] / V
    home = bases[team[i]] - pos[i]
    out[9:12], out[12] = rot @ home / D, np.linalg.norm(home) / D
    enemy_bases = [b for t, b in enumerate(bases) if t != team[i]]
    if enemy_bases:
        nearest = min(enemy_bases, key=lambda b: np.sum((b - pos[i]) ** 2))
        rel = nearest - pos[i]
        out[13:16], out[16] = rot @ rel / D, np.linalg.norm(rel) / D
    dist = np.linalg.norm(pos - pos[i], axis=1)
    limit = sensor_range if sensor_range > 0 else np.inf
    order = sorted(range(len(pos)), key=lambda j: (dist[j], j))
    allies = [j for j in order if j != i and team[j] == team[i] and dist[j] <= limit][:k]
    enemies = [j for j in order if team[j] != team[i] and dist[j] <= limit][:k]
    for slot, j in enumerate(allies):
        o = 17 + 10 * slot
        out[o : o + 3], out[o + 3] = rot @ (pos[j] - pos[i]) / P, dist[j] / P
        out[o + 4 : o + 6] = att[j, :2] / np.pi
        out[o + 6] = wrap(att[j, 2] - yaw) / np.pi
        out[o + 7 : o + 10] = rot @ vel[j] / V
    for slot, j in enumerate(enemies):
        o = 67 + 7 * slot
        out[o : o + 3], out[o + 3] = rot @ (pos[j] - pos[i]) / P, dist[j] / P
        out[o + 4 : o + 7] = rot @ (vel[j] - vel[i]) / V
    return out


@pytest.fixture
def write_tree(tmp_path):
    """Writes a mission dict as YAML under tmp_path and returns its path."""
    counter = iter(range(1000))

    def write(tree: dict) -> Path:
        path = tmp_path / f"mission_{next(counter)}.yaml"
        path.write_text(yaml.safe_dump(tree, sort_keys=False))
        return path

    return write
