"""Training progress on stderr: a tqdm bar over the episodes (rate and ETA) with the iteration's scores.

The scores shown are those that tell how training goes when most fitness values are 0 or a few levels:
the best member, the population's mean and median, and the last test median of the mean policy; for
co-evolution, each team's, with its samples' win rate against the other team's. On a terminal the bar
redraws in place; elsewhere (CI logs, files) one line per iteration is printed, in the same format, so a
log reads as a history.
"""

from __future__ import annotations

import sys
import time

from tqdm import tqdm


def scores_text(row: dict, last_test: float | None) -> str:
    test = "-" if last_test is None else f"{last_test:.4g}"
    text = (f"best {row['train_max']:.4g}  mean {row['train_mean']:.4g}  median {row['train_median']:.4g}  "
            f"test {test}")
    if "win_rate" in row:  # co-evolution: the samples' games against the other team's current samples
        text += "  win -" if row["win_rate"] is None else f"  win {row['win_rate']:.0%}"
    return text


class Progress:
    def __init__(self, total_episodes: int, done: int = 0, stream=None, enabled: bool = True):
        self.total = total_episodes
        self.start_done = done
        self.stream = stream or sys.stderr
        self.enabled = enabled
        self.start = time.perf_counter()
        self.last_test: dict[str, float] = {}  # per side
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.bar = tqdm(total=total_episodes, initial=done, unit="ep", file=self.stream, dynamic_ncols=True,
                        disable=not self.tty)

    def update(self, iteration: int, iterations: int, done: int, rows: dict[str, dict]) -> None:
        """After an iteration: `done` episodes so far, `rows` each side's metrics row of the iteration
        (one side's scores are shown without its name)."""
        if not self.enabled:
            return
        for side, row in rows.items():
            if row.get("test_median") is not None:
                self.last_test[side] = row["test_median"]
        if len(rows) == 1:
            (side, row), = rows.items()
            scores = scores_text(row, self.last_test.get(side))
        else:
            scores = " | ".join(f"{side}: {scores_text(row, self.last_test.get(side))}" for side, row in rows.items())
        postfix = f"iter {iteration}/{iterations}  {scores}"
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
