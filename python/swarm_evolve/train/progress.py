"""Training progress on stderr: a tqdm bar over the episodes (rate and ETA) with the iteration's scores.

The scores shown are those that tell how training goes when most fitness values are 0 or a few levels:
the best member, the population's mean and median, and the last test median of the mean policy. On a
terminal the bar redraws in place; elsewhere (CI logs, files) one line per iteration is printed, in the
same format, so a log reads as a history.
"""

from __future__ import annotations

import sys
import time

from tqdm import tqdm


def scores_text(row: dict, last_test: float | None) -> str:
    test = "-" if last_test is None else f"{last_test:.4g}"
    return (f"best {row['train_max']:.4g}  mean {row['train_mean']:.4g}  median {row['train_median']:.4g}  "
            f"test {test}")


class Progress:
    def __init__(self, total_episodes: int, done: int = 0, stream=None, enabled: bool = True):
        self.total = total_episodes
        self.start_done = done
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.start = time.perf_counter()
        self.last_test: float | None = None
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.bar = tqdm(total=total_episodes, initial=done, unit="ep", file=self.stream, dynamic_ncols=True,
                        disable=not self.tty)

    def update(self, iteration: int, iterations: int, done: int, row: dict) -> None:
        """After an iteration: `done` episodes so far, `row` the iteration's metrics row."""
        if not self.enabled:
            return
        if row.get("test_median") is not None:
            self.last_test = row["test_median"]
        postfix = f"iter {iteration}/{iterations}  {scores_text(row, self.last_test)}"
        if self.tty:
            self.bar.total = self.total
            self.bar.set_postfix_str(postfix, refresh=False)
            self.bar.update(done - self.bar.n)
            return
        elapsed = time.perf_counter() - self.start
        rate = (done - self.start_done) / elapsed if elapsed > 0 else None
        # tqdm's own line layout, with the rate over this run only (a resumed run starts at `done`).
        line = tqdm.format_meter(done, self.total, elapsed, unit="ep", rate=rate, postfix=postfix)
        self.stream.write(line + "\n")
        self.stream.flush()

    def close(self) -> None:
        self.bar.close()
