"""Runners for evaluator tests that kill their worker process once: the first worker to find the flag
file removes it and dies mid-rollout, as an out-of-memory kill or a segfault would.

`crash_once` finds the flag through an environment variable, which spawned processes inherit;
`crash_once_at` is bound to it (functools.partial), which also reaches workers that a Ray instance
started before the test (they do not see the test's environment)."""

import os

from swarm_evolve.evaluate import rollout

FLAG_ENV = "SWARM_TEST_CRASH_FLAG"


def crash_once_at(flag, sim, members, seeds, gains):
    if flag:
        try:
            os.remove(flag)
        except FileNotFoundError:
            pass
        else:
            os._exit(17)
    return rollout(sim, members, seeds, gains)


def crash_once(sim, members, seeds, gains):
    return crash_once_at(os.environ.get(FLAG_ENV), sim, members, seeds, gains)
