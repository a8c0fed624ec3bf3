"""LocalPool at the moments issue #33 §2 found unguarded: a worker that dies while no job is pending
(between two `evaluate` calls) and workers that die or stall while the pool shuts down."""

import multiprocessing
import os
import signal
import threading
import time

import pytest

from swarm_evolve.evaluate import LocalPool
from tests.evaluate.test_evaluators import distribution, scores, seeded_jobs, sides, sim  # noqa: F401 (fixtures)

CLOSE_BOUND_S = 60  # STOP_GRACE_S plus a loaded machine's margin; the old shutdown never returned


def workers_of(pool: LocalPool) -> list[multiprocessing.Process]:
    processes = [p for p in multiprocessing.active_children() if p.is_alive()]
    assert len(processes) == pool.workers, processes
    return processes


def wait_until_broken(pool: LocalPool) -> None:
    """Until the pool's manager thread has seen the death, so the next call meets a broken pool while idle."""
    for _ in range(200):
        if pool._executor._broken:
            return
        time.sleep(0.05)
    pytest.fail("the pool never noticed its dead worker")


def test_a_worker_killed_between_two_calls_is_replaced(sides, distribution):
    with LocalPool(sides, 2) as pool:
        jobs = seeded_jobs()
        first = pool.evaluate(jobs, {"blue": distribution})
        os.kill(workers_of(pool)[0].pid, signal.SIGKILL)
        wait_until_broken(pool)
        again = pool.evaluate(jobs, {"blue": distribution})
        assert scores(again) == scores(first)
        assert pool.restarts == 1
        assert scores(pool.evaluate(jobs, {"blue": distribution})) == scores(first)


def close_within_bound(pool: LocalPool) -> None:
    closer = threading.Thread(target=pool.close, daemon=True)
    started = time.monotonic()
    closer.start()
    closer.join(CLOSE_BOUND_S)
    assert not closer.is_alive(), "close() hung"
    assert time.monotonic() - started < CLOSE_BOUND_S
    assert not multiprocessing.active_children()


@pytest.mark.parametrize("how", ["killed", "stalled"])
def test_the_pool_shuts_down_whatever_its_workers_state(sides, distribution, how):
    """A killed worker, and one that cannot take its sentinel (stopped here; in the wild, blocked on the job
    queue's lock that a killed worker held): close() returns within its bound and leaves no worker."""
    pool = LocalPool(sides, 2)
    pool.evaluate(seeded_jobs(2), {"blue": distribution})
    victim = workers_of(pool)[0]
    os.kill(victim.pid, signal.SIGKILL if how == "killed" else signal.SIGSTOP)
    close_within_bound(pool)


def test_an_interrupted_call_with_large_jobs_queued_ends_every_thread(sides):
    """Ctrl-C while the one worker runs a long chunk and explicit members (16 KB each, more than a pipe
    holds) wait in the job queue: the worker is killed after the grace, and the queue's feeder thread,
    blocked on the full pipe, must not keep the executor's thread alive (the interpreter joins it at exit)."""
    import functools

    import numpy as np

    from swarm_evolve.evaluate import EpisodeJob, ExplicitMember
    from tests.evaluate.killed_pool import slow_rollout

    vector = np.zeros(sides["blue"].size)
    jobs = [EpisodeJob(i, "blue", ExplicitMember(vector + i), (i,)) for i in range(200)]

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    previous = signal.signal(signal.SIGALRM, interrupt)
    started = time.monotonic()
    try:
        signal.alarm(3)
        with pytest.raises(KeyboardInterrupt), LocalPool(sides, 1, runner=functools.partial(slow_rollout, 60)) as pool:
            pool.evaluate(jobs)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    assert time.monotonic() - started < CLOSE_BOUND_S
    managers = [t for t in threading.enumerate() if type(t).__name__ == "_ExecutorManagerThread"]
    assert not managers and not multiprocessing.active_children()
