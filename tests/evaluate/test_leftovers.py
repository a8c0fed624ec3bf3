"""Killing a run's whole process group (issue #33 §8) kills the resource tracker too, so nothing removes
the pool's parameter board and semaphores from /dev/shm; the next pool that starts removes them."""

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from swarm_evolve.evaluate import leftovers

REPO = Path(__file__).resolve().parents[2]
SHM = Path("/dev/shm")

pytestmark = pytest.mark.skipif(not SHM.is_dir(), reason="names are files in /dev/shm on Linux only")


def shm_file(name: str) -> Path:
    """The file behind a shared-memory or semaphore name (glibc: sem.NAME for a semaphore)."""
    name = name.lstrip("/")
    return SHM / (name if name.startswith("psm_") else f"sem.{name}")


def test_the_next_pool_removes_what_a_killed_process_group_left(sides):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(p for p in (str(REPO), os.environ.get("PYTHONPATH")) if p)}
    child = subprocess.Popen([sys.executable, "-m", "tests.evaluate.killed_pool"], cwd=REPO, env=env,
                             stdout=subprocess.PIPE, text=True, start_new_session=True)
    try:
        held = json.loads(child.stdout.readline())
    finally:
        os.killpg(child.pid, signal.SIGKILL)  # the main process, its workers and its resource tracker
        child.wait()
    names = [held["segment"], *held["semaphores"]]
    assert len(held["semaphores"]) == 5
    left = [n for n in names if shm_file(n).exists()]
    assert left == names, "the kill of the group should have left every name behind"

    from swarm_evolve.evaluate import LocalPool

    with LocalPool(sides, 1):
        assert not [n for n in names if shm_file(n).exists()]
        assert not Path(held["record"]).exists()


def test_a_live_pools_names_are_left_alone(sides):
    from swarm_evolve.evaluate import LocalPool

    with LocalPool(sides, 1) as pool:
        assert not {pool._shm.name, *pool._record.names["semaphores"]} & set(leftovers.clean_dead())
        assert shm_file(pool._shm.name).exists() and pool._record.path.exists()
    assert not pool._record.path.exists()


@pytest.fixture(scope="module")
def sides():
    from swarm_evolve.layout import policy_layout
    from swarm_evolve.sim import Simulator

    return {"blue": policy_layout(Simulator(REPO / "tests" / "train" / "missions" / "train_small.yaml"), "attack")}
