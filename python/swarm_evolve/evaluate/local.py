"""`LocalPool`: the evaluator protocol on a process pool of this machine.

Workers (spawned, so nothing of the parent's state leaks in) compile the mission once. Per call the
sides' distributions are written once into shared memory; a job then carries only its seeds and, for a
seeded member, (noise seed, sign). Jobs travel in chunks (evaluate/chunks.py), so a worker's rollout
batches several episodes. A worker that dies takes its pool with it (concurrent.futures reports
BrokenProcessPool): the pool is rebuilt and the unfinished chunks run again, so a lost episode never fails
an iteration. That holds at every moment: a worker that dies between two calls breaks the pool while no
job is pending, and the next call's first submit finds it broken, so submitting rebuilds it too.

Stopping a pool never waits on a worker without a bound. concurrent.futures' own shutdown joins every
worker after sending each a sentinel; a worker that cannot take its sentinel (stopped, or blocked on the
job queue's lock that a killed worker held) would keep it waiting forever. Here the workers get
STOP_GRACE_S to leave, and whatever is still alive then is killed.
"""

from __future__ import annotations

import multiprocessing
import os
import secrets
import signal
import threading
import time
from collections.abc import Mapping, Sequence
from contextlib import contextmanager
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing import resource_tracker, shared_memory

import numpy as np

from swarm_evolve.evaluate import leftovers, worker
from swarm_evolve.evaluate.chunks import guided_chunks
from swarm_evolve.evaluate.context import ROLLOUT_BATCH, check_jobs, rollout
from swarm_evolve.evaluate.jobs import Distribution, EpisodeJob, SampleResult
from swarm_evolve.layout import Layout

STOP_GRACE_S = 5.0  # an idle worker leaves within milliseconds of its sentinel


def tracked_segment(size: int) -> shared_memory.SharedMemory:
    """A new shared-memory segment that the resource tracker knows before it exists.

    `SharedMemory(create=True)` creates the segment first and tells the tracker afterwards, and the first
    registration also starts the tracker process: a parent killed in that window (milliseconds) leaves a
    /dev/shm file that nothing ever removes. Registered first, a segment is freed when its owner dies at
    any moment; a name registered but never created costs the tracker one warning.
    """
    while True:
        name = f"psm_{secrets.token_hex(4)}"  # the standard library's own form of name
        resource_tracker.register(f"/{name}", "shared_memory")
        try:
            return shared_memory.SharedMemory(name=name, create=True, size=size)
        except FileExistsError:
            resource_tracker.unregister(f"/{name}", "shared_memory")  # another's segment: keep its entry out
        except BaseException:
            resource_tracker.unregister(f"/{name}", "shared_memory")
            raise


@contextmanager
def signals_held():
    """Holds Ctrl-C and SIGTERM back until the block ends, then raises them as they would have been.

    Submitting a task spawns a worker while the pool has fewer than it may; the parent then writes the
    worker's start-up data (the sides, some 100 KB) into a pipe, a write that blocks until the child, still
    importing, has read it. An interrupt inside that write cuts the data, and the child prints an
    UnpicklingError traceback on the user's terminal. The hold lasts as long as the spawning, a fraction of
    a second per worker. Only the main thread handles signals, so elsewhere this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = {sig: signal.signal(sig, lambda signum, frame: caught.append(signum))
                for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    for sig in dict.fromkeys(caught):
        handler = previous[sig]
        if callable(handler):
            handler(sig, None)
        elif handler == signal.SIG_DFL:
            os.kill(os.getpid(), sig)  # the default action, now that the spawning is over


class LocalPool:
    """Evaluates jobs on `workers` processes. `sides` maps each side's name to its layout.

    `runner(sim, members, seeds, gains) -> list[EpisodeResult]` runs a worker's batch of episodes; the default
    is `Simulator.rollout`. It must be a picklable module-level function.
    """

    def __init__(self, sides: Mapping[str, Layout], workers: int, runner=None, max_retries: int = 3):
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.sides = dict(sides)
        self.workers = workers
        self.max_retries = max_retries
        self._runner = runner or rollout
        self._version = 0
        leftovers.clean_dead()  # what pools of killed process groups left in /dev/shm
        self._shm = tracked_segment(8 * worker.board_size(self.sides))
        self._record = leftovers.Record(self._shm.name)
        self._board = np.ndarray((worker.board_size(self.sides),), dtype=np.float64, buffer=self._shm.buf)
        self._board[:] = 0.0
        self._executor = None
        self.restarts = 0

    # -- lifecycle -----------------------------------------------------------------------------------
    def _start(self) -> ProcessPoolExecutor:
        if self._executor is None:
            context = multiprocessing.get_context("spawn")
            self._executor = ProcessPoolExecutor(self.workers, mp_context=context, initializer=worker.init,
                                                 initargs=(self.sides, self._shm.name, self._runner))
            self._record.semaphores(leftovers.semaphore_names(self._executor._call_queue,
                                                              self._executor._result_queue))
        return self._executor

    def _stop(self) -> None:
        """Ends the executor and its workers, whatever state they are in, within about STOP_GRACE_S."""
        executor, self._executor = self._executor, None
        if executor is None:
            return
        # Private, and the only handles there are on the workers and the thread that joins them.
        processes = list((executor._processes or {}).values())
        manager = executor._executor_manager_thread
        executor.shutdown(wait=False, cancel_futures=True)
        deadline = time.monotonic() + STOP_GRACE_S
        for process in processes:
            process.join(max(0.0, deadline - time.monotonic()))
        for process in processes:
            if process.is_alive():
                process.kill()
                process.join()
        if manager is not None:  # with every worker gone, its joins return at once
            manager.join(STOP_GRACE_S)

    def close(self, abandon: bool = False) -> None:
        """Shuts the workers down and frees the board. `abandon` (a call interrupted by Ctrl-C, SIGTERM or
        an error) ends them at once instead of letting each finish its chunk, which takes seconds."""
        if abandon and self._executor is not None:
            self._terminate_workers()
        self._stop()
        if self._shm is not None:
            del self._board
            self._shm.close()
            try:
                self._shm.unlink()
            except FileNotFoundError:  # removed from outside (by hand); an interrupt must still read as one
                pass
            self._shm = None
            self._record.remove()

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, traceback):
        self.close(abandon=exc_type is not None)

    def _terminate_workers(self) -> None:
        # SIGTERM ends a worker wherever it is, inside the engine too (workers keep its default action);
        # the executor then finds them gone and its shutdown returns at once. The executor has no public
        # way to reach its processes before Python 3.14 (terminate_workers).
        for process in list((self._executor._processes or {}).values()):
            process.terminate()

    # -- evaluation ----------------------------------------------------------------------------------
    def evaluate(self, jobs: Sequence[EpisodeJob],
                 distributions: Mapping[str, Distribution] | None = None) -> list[SampleResult]:
        """Runs every job; results in job order."""
        jobs = list(jobs)
        distributions = dict(distributions or {})
        check_jobs(self.sides, jobs, distributions)
        for side, d in distributions.items():
            if side not in self.sides or np.shape(d.centre) != (self.sides[side].size,):
                raise ValueError(f"a distribution for side '{side}' of shape {np.shape(d.centre)} fits no side "
                                 f"of this pool ({', '.join(f'{s}: {l.size}' for s, l in self.sides.items())})")
        if distributions:
            self._version += 1
            worker.write_board(self._board, self.sides, self._version, distributions)
        # A task here costs a pickle and a pipe (well under a millisecond): up to one rollout's batch, then
        # down to single episodes at the end of the call.
        chunks = guided_chunks(jobs, self.workers, 1, ROLLOUT_BATCH)
        return [result for chunk in self._run(chunks) for result in chunk]

    def _run(self, chunks: list[list[EpisodeJob]]) -> list[list[SampleResult]]:
        done_chunks: dict[int, list[SampleResult]] = {}
        attempts = dict.fromkeys(range(len(chunks)), 0)
        pending = list(range(len(chunks)))
        while pending:
            futures = self._submit(chunks, pending)
            pending = []
            broken = False
            while futures:
                finished, _ = wait(futures, return_when=FIRST_COMPLETED)
                for future in finished:
                    c = futures.pop(future)
                    try:
                        done_chunks[c] = future.result()
                    except BrokenProcessPool:
                        broken = True
                        attempts[c] += 1
                        if attempts[c] > self.max_retries:
                            first = chunks[c][0].index
                            raise RuntimeError(f"the jobs from sample {first} lost their worker {attempts[c]} "
                                               f"times; giving up") from None
                        pending.append(c)
            if broken:
                self._stop()
                self.restarts += 1
        return [done_chunks[c] for c in range(len(chunks))]

    def _submit(self, chunks: list[list[EpisodeJob]], pending: list[int]) -> dict:
        """Submits the pending chunks: {future: chunk}. A pool that broke while idle (a worker died between
        calls) refuses the first submit; it is rebuilt and every pending chunk submitted to the new one."""
        for _ in range(self.max_retries + 1):
            executor = self._start()
            try:
                with signals_held():  # the first submissions spawn the workers
                    return {executor.submit(worker.run_chunk, self._version, chunks[c]): c for c in pending}
            except BrokenProcessPool:
                self._stop()
                self.restarts += 1
        raise RuntimeError(f"the worker pool broke {self.max_retries + 1} times before its jobs could be sent; "
                           f"giving up")
