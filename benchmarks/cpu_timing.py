"""How the performance benchmarks time code on a shared machine (docs/performance.md): pinned to one core,
by this thread's CPU time, best of several windows, with the spread reported beside the best.

A wall clock on a loaded machine also counts the time the scheduler gives other processes: it makes code
look slower, and a peak microkernel look lower than the core is, so a kernel then looks closer to its peak
than it is. CPU time counts only this thread's own cycles; what another process on the same core still
costs (caches, frequency) shows as the spread between windows.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from typing import Callable

from swarm_evolve import _core


def pin(core: int | None) -> int:
    """Pins this process to one core (as `taskset -c CORE` does): the last allowed one unless given."""
    allowed = sorted(os.sched_getaffinity(0))
    core = allowed[-1] if core is None else core
    if core not in allowed:
        raise SystemExit(f"error: --core {core} is not one of this process's cores {allowed}")
    os.sched_setaffinity(0, {core})
    return core


@dataclass
class Spread:
    """The best (smallest) of several windows' seconds, and the largest, for the spread."""

    best: float
    worst: float

    @property
    def spread(self) -> float:
        return self.worst / self.best - 1.0


def cpu_windows(windows: int, body: Callable[[], object]) -> tuple[Spread, list]:
    """Runs `body` `windows` times; its CPU seconds on this thread as a Spread, and every window's result."""
    seconds, results = [], []
    for _ in range(windows):
        start = time.thread_time()
        results.append(body())
        seconds.append(time.thread_time() - start)
    return Spread(min(seconds), max(seconds)), results


def fp32_peak(windows: int, seconds: float = 0.2) -> Spread:
    """One core's fp32 FMA peak, GFLOP/s: independent vector FMA chains, in registers, timed by CPU time
    (_core._testing.peak_gflops). Best and worst of `windows` (here best is the largest)."""
    rates = [_core._testing.peak_gflops("fp32", seconds) for _ in range(windows)]
    return Spread(max(rates), min(rates))
