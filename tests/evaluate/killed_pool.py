"""A process that opens a LocalPool, runs one call and waits to be killed with its whole process group
(tests/evaluate/test_leftovers.py): it prints the pool's record file and its names, then sleeps. Also a
runner that stalls a worker (tests/evaluate/test_local_pool.py)."""

import json
import sys
import time
from pathlib import Path

import numpy as np

from swarm_evolve.evaluate import Distribution, EpisodeJob, LocalPool, SeededMember
from swarm_evolve.layout import policy_layout
from swarm_evolve.sim import Simulator

MISSION = Path(__file__).parents[1] / "train" / "missions" / "train_small.yaml"


def slow_rollout(seconds, sim, members, seeds, gains):
    """A worker's runner that takes `seconds` before it runs its batch: a chunk longer than any grace."""
    from swarm_evolve.evaluate.context import rollout

    time.sleep(seconds)
    return rollout(sim, members, seeds, gains)

if __name__ == "__main__":
    sides = {"blue": policy_layout(Simulator(MISSION), "attack")}
    pool = LocalPool(sides, 1)
    size = sides["blue"].size
    pool.evaluate([EpisodeJob(0, "blue", SeededMember(1, 1.0), (0,))],
                  {"blue": Distribution(np.zeros(size), np.full(size, 0.1))})
    print(json.dumps({"record": str(pool._record.path), **pool._record.names}), flush=True)
    time.sleep(600)
    sys.exit(1)
