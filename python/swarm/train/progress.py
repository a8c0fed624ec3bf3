"""A one-line progress bar on stderr: episodes done, episodes/s, ETA and the current median score.

On a terminal it redraws in place; elsewhere (CI logs, files) it prints one line per iteration.
"""

from __future__ import annotations

import sys
import time


def _clock(seconds: float) -> str:
    seconds = int(max(seconds, 0))
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Progress:
    def __init__(self, total_episodes: int, done: int = 0, stream=None, enabled: bool = True):
        self.total = total_episodes
        self.start_done = done
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.start = time.perf_counter()
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()

    def update(self, iteration: int, iterations: int, done: int, median: float) -> None:
        if not self.enabled:
            return
        elapsed = time.perf_counter() - self.start
        rate = (done - self.start_done) / elapsed if elapsed > 0 else 0.0
        eta = (self.total - done) / rate if rate > 0 else 0.0
        width = 24
        filled = int(width * done / self.total) if self.total else width
        bar = "#" * filled + "-" * (width - filled)
        line = (f"[{bar}] iter {iteration}/{iterations}  episodes {done}/{self.total}  {rate:.1f} ep/s  "
                f"ETA {_clock(eta)}  median {median:.4g}")
        if self.tty:
            self.stream.write("\r" + line)
            if done >= self.total:
                self.stream.write("\n")
        else:
            self.stream.write(line + "\n")
        self.stream.flush()
