"""A runner for LocalPool tests that kills its worker process once: the first worker to find the flag
file removes it and dies mid-episode, as an out-of-memory kill or a segfault would."""

import os

from swarm.evaluate.worker import run_policy_episode

FLAG_ENV = "SWARM_TEST_CRASH_FLAG"


def crash_once(sim, policy, params, seed):
    flag = os.environ.get(FLAG_ENV)
    if flag:
        try:
            os.remove(flag)
        except FileNotFoundError:
            pass
        else:
            os._exit(17)
    return run_policy_episode(sim, policy, params, seed)
