"""Shared fixtures for the viz tests: small synthetic replays on disk and a way to run swarm-replay."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve.viz import make_synthetic_replay

PYTHON_ROOT = Path(swarm_evolve.__file__).resolve().parent.parent


@pytest.fixture
def replay() -> dict:
    """50 steps, 6 agents: small enough that the whole viz suite stays fast."""
    return make_synthetic_replay(T=50, N=6, seed=0)


@pytest.fixture
def write_replay(tmp_path):
    """write_replay(data, name="replay.npz") -> path of an .npz written the way the engine writes it."""
    def write(data: dict, name: str = "replay.npz") -> Path:
        path = tmp_path / name
        np.savez_compressed(path, **data)
        return path

    return write


@pytest.fixture
def replay_path(replay, write_replay) -> Path:
    return write_replay(replay)


@pytest.fixture
def cli(tmp_path):
    """cli(*args, path=None) -> CompletedProcess of `python -m swarm_evolve.cli.replay args` in a fresh process, so
    the real exit code and stderr (and any traceback) are what a user would see. `path` replaces PATH."""
    def run(*args: str, path: str | None = None) -> subprocess.CompletedProcess:
        env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(PYTHON_ROOT), os.environ.get("PYTHONPATH", "")]))
        if path is not None:
            env["PATH"] = path
        return subprocess.run([sys.executable, "-m", "swarm_evolve.cli.replay", *map(str, args)], env=env, cwd=tmp_path,
                              capture_output=True, text=True, timeout=120)

    return run
