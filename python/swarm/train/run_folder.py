"""The run folder: resolved mission and config, metrics, checkpoints and policy files.

Everything that must survive a crash is written to a temporary file in the same folder and renamed over
the old one (os.replace is atomic on POSIX), so a reader sees the old file or the new, never half.
"""

from __future__ import annotations

import csv
import json
import os
from pathlib import Path

import numpy as np

CONFIG = "config.json"
MISSION = "mission.yaml"
CHECKPOINT = "checkpoint.npz"
METRICS_JSONL = "metrics.jsonl"
METRICS_CSV = "metrics.csv"
BEST = "best.npz"
LATEST = "latest.npz"


def atomic_write(path: Path, write) -> None:
    """Calls write(file object) on a temporary file, fsyncs it, then renames it to `path`."""
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def atomic_text(path: Path, text: str) -> None:
    atomic_write(path, lambda f: f.write(text.encode()))


def save_checkpoint(folder: Path, arrays: dict[str, np.ndarray]) -> None:
    atomic_write(folder / CHECKPOINT, lambda f: np.savez(f, **arrays))


def load_checkpoint(folder: Path) -> dict[str, np.ndarray]:
    with np.load(folder / CHECKPOINT, allow_pickle=False) as data:
        return {key: data[key] for key in data.files}


class MetricsLog:
    """metrics.jsonl and metrics.csv, one row per iteration, with the same columns."""

    def __init__(self, folder: Path, columns: list[str]):
        self.jsonl = folder / METRICS_JSONL
        self.csv = folder / METRICS_CSV
        self.columns = columns

    def truncate_after(self, iteration: int) -> None:
        """Drops rows a crash left behind after the last checkpoint, so a resumed run appends cleanly."""
        rows = [r for r in self.read() if r["iteration"] <= iteration]
        atomic_text(self.jsonl, "".join(json.dumps(r) + "\n" for r in rows))
        self._rewrite_csv(rows)

    def append(self, row: dict) -> None:
        with open(self.jsonl, "a") as f:
            f.write(json.dumps(row) + "\n")
        new = not self.csv.exists()
        with open(self.csv, "a", newline="") as f:
            writer = csv.DictWriter(f, self.columns)
            if new:
                writer.writeheader()
            writer.writerow({k: ("" if row.get(k) is None else row[k]) for k in self.columns})

    def read(self) -> list[dict]:
        if not self.jsonl.exists():
            return []
        return [json.loads(line) for line in self.jsonl.read_text().splitlines() if line.strip()]

    def _rewrite_csv(self, rows: list[dict]) -> None:
        import io

        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, self.columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if row.get(k) is None else row[k]) for k in self.columns})
        atomic_text(self.csv, buffer.getvalue())
