"""The evaluator protocol: what the trainer (and co-evolution, matches) asks of any pool of workers.

    results = evaluator.evaluate(jobs, distributions)   # one SampleResult per job, in job order

`distributions` ({side: Distribution}) is published once per call, before any job runs; a seeded member
is rebuilt from its side's. Every evaluator runs `run_jobs` on an `EvaluationContext` built from the same
sides, so all of them give the same bits; `tests/evaluate/` is the suite each one must pass. An evaluator given a
deadline (RayPool's) may return None for the jobs it skipped; without one, every job has its result.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol

from swarm_evolve.evaluate.jobs import Distribution, EpisodeJob, SampleResult


class Evaluator(Protocol):
    def evaluate(self, jobs: Sequence[EpisodeJob],
                 distributions: Mapping[str, Distribution] | None = None) -> list[SampleResult | None]: ...

    def close(self) -> None: ...
