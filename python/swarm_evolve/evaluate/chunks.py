"""How an evaluator cuts a call's jobs into tasks: guided self-scheduling (Polychronopoulos & Kuck, 1987).

Each task takes about a quarter of one worker's share of the episodes not yet handed out, within the
evaluator's bounds: big tasks first, when their cost per task matters, then smaller and smaller ones, so
the workers finish together instead of one running a last big task while the others idle.
"""

from __future__ import annotations

import math

from swarm_evolve.evaluate.jobs import EpisodeJob


def guided_chunks(jobs: list[EpisodeJob], workers: int, smallest: int, largest: int) -> list[list[EpisodeJob]]:
    """Consecutive jobs in chunks of `smallest` to `largest` episodes (the last may hold fewer), sizes never
    growing. A job is never split (its result is one sample), so a job of more than `largest` episodes is
    a chunk of its own."""
    remaining = sum(len(job.seeds) for job in jobs)

    def share() -> int:
        return min(largest, max(smallest, math.ceil(remaining / (4 * workers))))

    chunks, current, count, target = [], [], 0, share()
    for job in jobs:
        if current and count + len(job.seeds) > largest:
            chunks.append(current)
            current, count, target = [], 0, share()
        current.append(job)
        count += len(job.seeds)
        remaining -= len(job.seeds)
        if count >= target:
            chunks.append(current)
            current, count, target = [], 0, share()
    return chunks + ([current] if current else [])
