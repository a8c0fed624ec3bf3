"""`LocalPool`: a process pool whose workers compile the mission once and rebuild each member from its
noise seed.

Per iteration the centre and σ are written once into shared memory; a job carries only (sample index,
noise seed, sign, episode seeds). Results come back in sample order. A worker that dies takes its pool
with it (concurrent.futures reports BrokenProcessPool): the pool is rebuilt and the unfinished jobs are
run again, so a lost episode never fails an iteration.
"""

from __future__ import annotations

import multiprocessing
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from multiprocessing import shared_memory

import numpy as np

from swarm.evaluate import worker
from swarm.mission import MissionSpec


@dataclass(frozen=True)
class SampleResult:
    """The episodes of one sample: per-episode team scores and statistics."""

    index: int
    scores: dict[str, list[float]]  # team -> one score per episode
    stats: list[dict]               # per episode: {team: {statistic: value}}
    wall_time: float = 0.0          # seconds the worker spent running these episodes

    def mean_score(self, team: str) -> float:
        return float(np.mean(self.scores[team]))


class LocalPool:
    """Evaluates members of a population on `workers` processes.

    `runner(sim, policy_name, params, seed) -> EpisodeResult` runs one episode; the default runs the
    mission with `params` as the named policy. It must be a picklable module-level function.
    """

    def __init__(self, mission: MissionSpec, workers: int, policy: str, n_params: int, runner=None,
                 max_retries: int = 3):
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.mission = mission
        self.workers = workers
        self.policy = policy
        self.n_params = n_params
        self.max_retries = max_retries
        self._runner = runner or worker.run_policy_episode
        self._version = 0
        self._shm = shared_memory.SharedMemory(create=True, size=8 * (1 + 2 * n_params))
        self._board = np.ndarray((1 + 2 * n_params,), dtype=np.float64, buffer=self._shm.buf)
        self._executor = None
        self.restarts = 0

    # -- lifecycle -----------------------------------------------------------------------------------
    def _start(self) -> ProcessPoolExecutor:
        if self._executor is None:
            context = multiprocessing.get_context("spawn")
            self._executor = ProcessPoolExecutor(
                self.workers, mp_context=context, initializer=worker.init,
                initargs=(self.mission, self.policy, self.n_params, self._shm.name, self._runner))
        return self._executor

    def close(self) -> None:
        if self._executor is not None:
            self._executor.shutdown(wait=True, cancel_futures=True)
            self._executor = None
        if self._shm is not None:
            del self._board
            self._shm.close()
            self._shm.unlink()
            self._shm = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- evaluation ----------------------------------------------------------------------------------
    def publish(self, center: np.ndarray, sigma) -> int:
        """Writes the parameters every job of the coming batch uses; returns their version."""
        center = np.asarray(center, dtype=np.float64)
        if center.shape != (self.n_params,):
            raise ValueError(f"centre has shape {center.shape}; the policy has {self.n_params} parameters")
        self._version += 1
        self._board[1 : 1 + self.n_params] = center
        self._board[1 + self.n_params :] = np.broadcast_to(np.asarray(sigma, dtype=np.float64), (self.n_params,))
        self._board[0] = self._version
        return self._version

    def evaluate(self, population, seeds: list[list[int]]) -> list[SampleResult]:
        """Scores every member of `population` on its episode seeds; results in sample order."""
        if len(seeds) != len(population):
            raise ValueError(f"{len(seeds)} seed lists for {len(population)} samples")
        version = self.publish(population.center, population.sigma)
        if population.seeded:
            jobs = [(version, i, int(population.noise_seeds[i]), float(population.signs[i]), list(seeds[i]), None)
                    for i in range(len(population))]
        else:  # sampled by a third-party library (sep-CMA): the members themselves have to travel
            jobs = [(version, i, 0, 0.0, list(seeds[i]), population.explicit_members[i])
                    for i in range(len(population))]
        return self._run(jobs)

    def evaluate_params(self, params: np.ndarray, seeds: list[int]) -> SampleResult:
        """Scores one parameter vector (σ = 0: e.g. the mean policy for a test evaluation)."""
        version = self.publish(params, 0.0)
        return self._run([(version, 0, 0, 0.0, list(seeds), None)])[0]

    def _run(self, jobs: list[tuple]) -> list[SampleResult]:
        results: dict[int, SampleResult] = {}
        attempts = {job[1]: 0 for job in jobs}
        pending = list(jobs)
        while pending:
            executor = self._start()
            futures = {executor.submit(worker.run_job, job): job for job in pending}
            pending = []
            broken = False
            while futures:
                done, _ = wait(futures, return_when=FIRST_COMPLETED)
                for future in done:
                    job = futures.pop(future)
                    try:
                        result = future.result()
                    except BrokenProcessPool:
                        broken = True
                        attempts[job[1]] += 1
                        if attempts[job[1]] > self.max_retries:
                            raise RuntimeError(f"sample {job[1]} lost its worker {attempts[job[1]]} times; giving up")
                        pending.append(job)
                        continue
                    results[result.index] = result
            if broken:
                self._executor.shutdown(wait=True, cancel_futures=True)
                self._executor = None
                self.restarts += 1
        return [results[job[1]] for job in jobs]
