"""`RayPool`: the evaluator protocol on Ray actors, on this machine or across a cluster.

Each actor builds one EvaluationContext when it starts, so it compiles the mission once. Per call the
sides' distributions go into the object store once (`ray.put`); every task carries that reference and a
chunk of jobs worth 10-50 episodes, since one Ray task costs about a millisecond, the chunks shrinking
towards the end of the call (evaluate/chunks.py). The driver keeps two chunks queued on each actor (one
running, one waiting, so an actor never idles on a round trip), giving every actor its first before any
its second, and hands the next chunk to whichever actor returns first.

Faults: when an actor's process dies (killed, out of memory, its node lost), its tasks fail with an
actor error. Its chunks go back into the queue and a fresh actor takes its place. A job's result is a pure
function of the job (see context.py), so the call returns the same results as an undisturbed one.

Deadline: with `deadline` seconds, a call stops waiting once the deadline has passed and at least half of
its jobs are done; the jobs not done come back as None (`skipped`). Their chunks keep running on their
actors, which take new work only once they are through, so no later chunk waits behind a straggler.
"""

from __future__ import annotations

import math
import os
import socket
import time
from collections import deque
from collections.abc import Mapping, Sequence

import numpy as np

from swarm_evolve.evaluate.chunks import guided_chunks
from swarm_evolve.evaluate.context import EvaluationContext, check_jobs, rollout, run_jobs
from swarm_evolve.evaluate.errors import EvaluatorError
from swarm_evolve.evaluate.jobs import Distribution, EpisodeJob, SampleResult
from swarm_evolve.layout import Layout

MIN_EPISODES, MAX_EPISODES = 10, 50  # per task: amortizes the task's cost, still balances the actors
QUEUED_PER_ACTOR = 2
START_TIMEOUT = 120.0  # seconds for the actors to start: past it, the cluster has no room for them


def import_ray():
    try:
        import ray
    except ImportError:
        raise EvaluatorError("the ray backend needs Ray; install it with: pip install 'swarm-evolve[ray]'") from None
    return ray


class EpisodeActor:
    """One Ray actor: a compiled mission and the pure `run_jobs`."""

    def __init__(self, sides: dict, runner):
        self.context = EvaluationContext(sides, runner)

    def run(self, distributions: dict, jobs: list) -> tuple[list[SampleResult], float]:
        started = time.perf_counter()
        self.context.distributions = distributions
        return run_jobs(self.context, jobs), time.perf_counter() - started

    def pid(self) -> int:
        return os.getpid()


def chunk_jobs(jobs: list[EpisodeJob], actors: int) -> list[list[EpisodeJob]]:
    """Tasks of 10-50 episodes, shrinking towards the end of the call (see guided_chunks)."""
    return guided_chunks(jobs, actors, MIN_EPISODES, MAX_EPISODES)


class RayPool:
    """Evaluates jobs on `workers` Ray actors. `sides` maps each side's name to its layout.

    `address` is a running cluster's ("auto" or HOST:PORT); without one, and when this process has not
    connected to Ray yet, a local instance is started and shut down by `close()`. `runner` is as for
    LocalPool: a picklable module-level function (or a functools.partial of one). Each actor reserves
    `cpus_per_actor` of Ray's CPUs (1: one actor per core).
    """

    def __init__(self, sides: Mapping[str, Layout], workers: int, runner=None, *, address: str | None = None,
                 deadline: float | None = None, max_retries: int = 3, cpus_per_actor: float = 1.0):
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        if deadline is not None and not deadline > 0:
            raise ValueError(f"deadline must be a number of seconds > 0, got {deadline!r}")
        self._ray = ray = import_ray()
        self.sides = dict(sides)
        self.workers = workers
        self.deadline = deadline
        self.max_retries = max_retries
        self.restarts = 0
        self.last_call: dict = {}
        self._owns_ray = False
        if not ray.is_initialized():
            connect(ray, address)
            self._owns_ray = address is None
        cpus = ray.cluster_resources().get("CPU", 0)
        if workers * cpus_per_actor > cpus:
            self.close()
            raise EvaluatorError(f"--workers {workers} is more than the Ray cluster's {cpus:g} CPUs hold")
        self._actor_class = ray.remote(num_cpus=cpus_per_actor, max_restarts=0,
                                       scheduling_strategy="SPREAD")(EpisodeActor)
        self._setup = (ray.put(self.sides), runner or rollout)
        self._actors = [self._actor_class.remote(*self._setup) for _ in range(workers)]
        self._await_start()
        # Per actor, its unfinished tasks: reference -> chunk number in the current call, or None for a
        # task a deadline left behind in an earlier call.
        self._queued: list[dict] = [{} for _ in range(workers)]

    # -- lifecycle -----------------------------------------------------------------------------------
    def close(self) -> None:
        for actor in getattr(self, "_actors", []):
            self._ray.kill(actor)
        self._actors = []
        if self._owns_ray:
            self._ray.shutdown()
            self._owns_ray = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _await_start(self) -> None:
        """Waits for every actor to compile its mission, so that a cluster without room for them, or a node
        that cannot import swarm_evolve, is one error here rather than a call that never returns."""
        ray = self._ray
        started = [actor.pid.remote() for actor in self._actors]
        ready, pending = ray.wait(started, num_returns=len(started), timeout=START_TIMEOUT)
        try:
            ray.get(ready)
        except ray.exceptions.RayActorError as error:
            self.close()
            raise EvaluatorError(f"a Ray actor failed to start: {str(error).strip().splitlines()[-1]}") from None
        if pending:
            self.close()
            raise EvaluatorError(f"{len(pending)} of {self.workers} Ray actors did not start in {START_TIMEOUT:g} s; "
                                 f"other work holds the cluster's CPUs")

    def pids(self) -> list[int]:
        """The actors' process ids, in actor order (tests kill them)."""
        return self._ray.get([actor.pid.remote() for actor in self._actors])

    # -- evaluation ----------------------------------------------------------------------------------
    def evaluate(self, jobs: Sequence[EpisodeJob],
                 distributions: Mapping[str, Distribution] | None = None) -> list[SampleResult | None]:
        """Runs the jobs; results in job order, None for a job a deadline skipped."""
        jobs = list(jobs)
        distributions = {side: Distribution(np.asarray(d.centre, dtype=np.float64),
                                            np.broadcast_to(np.asarray(d.sigma, dtype=np.float64),
                                                            np.shape(d.centre)))
                         for side, d in (distributions or {}).items()}
        check_jobs(self.sides, jobs, distributions)
        for side, d in distributions.items():
            if side not in self.sides or d.centre.shape != (self.sides[side].size,):
                raise ValueError(f"a distribution for side '{side}' of shape {d.centre.shape} fits no side "
                                 f"of this pool ({', '.join(f'{s}: {l.size}' for s, l in self.sides.items())})")
        started = time.perf_counter()
        chunks = chunk_jobs(jobs, self.workers)
        done, stats = self._run(self._ray.put(distributions), chunks, started)
        results = [result for c, chunk in enumerate(chunks) for result in (done.get(c) or [None] * len(chunk))]
        stats["wall_s"] = time.perf_counter() - started
        stats["skipped_jobs"] = sum(r is None for r in results)
        self.last_call = stats
        return results

    def _run(self, published, chunks: list[list[EpisodeJob]], started: float):
        ray = self._ray
        done: dict[int, list[SampleResult]] = {}
        attempts = dict.fromkeys(range(len(chunks)), 0)
        waiting = deque(range(len(chunks)))
        needed = math.ceil(sum(len(chunk) for chunk in chunks) / 2)  # jobs done before a deadline may cut
        jobs_done = 0
        stats = {"dispatch_s": 0.0, "gather_s": 0.0, "compute_s": 0.0, "tasks": 0}
        while len(done) < len(chunks):
            timeout = None
            if self.deadline is not None and jobs_done >= needed:
                timeout = started + self.deadline - time.perf_counter()
                if timeout <= 0:
                    break
            mark = time.perf_counter()
            # Level by level, so that every free actor has a chunk running before any gets one waiting.
            for depth in range(1, QUEUED_PER_ACTOR + 1):
                for a in range(self.workers):
                    if None in self._queued[a].values():
                        continue  # a straggler from an earlier call: nothing more waits behind it
                    if waiting and len(self._queued[a]) < depth:
                        c = waiting.popleft()
                        self._queued[a][self._actors[a].run.remote(published, chunks[c])] = c
                        stats["tasks"] += 1
            stats["dispatch_s"] += time.perf_counter() - mark
            owner = {ref: a for a, queued in enumerate(self._queued) for ref in queued}
            ready, _ = ray.wait(list(owner), num_returns=1, timeout=timeout)
            mark = time.perf_counter()
            for ref in ready:
                a = owner[ref]
                c = self._queued[a].pop(ref, None)
                try:
                    results, seconds = ray.get(ref)
                except (ray.exceptions.RayActorError, ray.exceptions.WorkerCrashedError):
                    self._replace(a, c, waiting, attempts, chunks)
                    continue
                if c is not None:
                    done[c] = results
                    jobs_done += len(results)
                    stats["compute_s"] += seconds
            stats["gather_s"] += time.perf_counter() - mark
        for queued in self._queued:  # what a deadline cut keeps running; its results will be dropped
            for ref in queued:
                queued[ref] = None
        return done, stats

    def _replace(self, a: int, failed, waiting: deque, attempts: dict, chunks: list) -> None:
        """Actor `a` died: every chunk it held goes back into the queue, and a new actor takes its place."""
        lost = [c for c in (failed, *self._queued[a].values()) if c is not None]
        for c in lost:
            attempts[c] += 1
            if attempts[c] > self.max_retries:
                raise RuntimeError(f"the jobs from sample {chunks[c][0].index} lost their actor {attempts[c]} "
                                   f"times; giving up")
        waiting.extendleft(sorted(lost, reverse=True))
        self._ray.kill(self._actors[a])
        self._actors[a] = self._actor_class.remote(*self._setup)
        self._queued[a] = {}
        self.restarts += 1


def connect(ray, address: str | None) -> None:
    """Joins the cluster at `address`, or starts a local instance; an unreachable one is an EvaluatorError."""
    if address is None:
        ray.init(include_dashboard=False, logging_level="ERROR")
        return
    if address != "auto":
        host, sep, port = address.rpartition(":")
        if not sep or not host or not port.isdigit():
            raise EvaluatorError(f"--address {address}: expected auto or HOST:PORT")
        try:  # ray.init would retry an unreachable address for a minute; fail at once instead
            socket.create_connection((host, int(port)), timeout=5).close()
        except OSError as error:
            raise EvaluatorError(f"--address {address}: no Ray cluster reachable there ({error})") from None
    try:
        ray.init(address=address, logging_level="ERROR")
    except (ConnectionError, RuntimeError) as error:
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise EvaluatorError(f"--address {address}: cannot join the Ray cluster: {first}") from None
