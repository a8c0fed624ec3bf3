"""The run folder: resolved mission and config, metrics, checkpoints and policy files.

Everything that must survive a crash is written to a temporary file in the same folder and renamed over
the old one (os.replace is atomic on POSIX), so a reader sees the old file or the new, never half. The
metrics logs are appended to instead; a kill can tear their last line or leave rows past the last
checkpoint, so every start rewrites them from the rows it keeps (`MetricsLog.truncate_after`).
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import os
import zipfile
import zlib
from pathlib import Path

import numpy as np

CONFIG = "config.json"
MISSION = "mission.yaml"
CHECKPOINT = "checkpoint.npz"
METRICS_JSONL = "metrics.jsonl"
METRICS_CSV = "metrics.csv"
BEST = "best.npz"
LATEST = "latest.npz"


class RunFolderError(ValueError):
    """A run folder's file is damaged in a way no kill of this program leaves; the message says what to do."""


def temp_name(path: Path) -> Path:
    return path.with_name(f".{path.name}.tmp")


def is_temp(path: Path) -> bool:
    return path.name.startswith(".") and path.name.endswith(".tmp")


def remove_temp_files(folder: Path) -> None:
    """Drops the temporary files of writes a kill interrupted; the file each was to replace is intact."""
    for path in folder.iterdir():
        if is_temp(path) and path.is_file():
            path.unlink()


@contextlib.contextmanager
def naming(path: Path):
    """A write's OSError (a full disk, a read-only folder) names `path`: write() and fsync() raise it with
    no file name, and the command line's one-line error says which file could not be written."""
    try:
        yield
    except OSError as error:
        if error.filename is not None or error.errno is None:
            raise
        raise OSError(error.errno, error.strerror, str(path)) from None


def atomic_write(path: Path, write) -> None:
    """Calls write(file object) on a temporary file, fsyncs it, then renames it to `path`."""
    tmp = temp_name(path)
    with naming(path):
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
    path = folder / CHECKPOINT
    try:
        with np.load(path, allow_pickle=False) as data:
            return {key: data[key] for key in data.files}
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, zlib.error) as error:
        raise RunFolderError(f"{path} is damaged ({error}); delete it to restart the run from iteration 0 "
                             f"in the same folder, or start again in another --out") from None


class MetricsLog:
    """metrics.jsonl and metrics.csv, one row per iteration, with the same columns."""

    def __init__(self, folder: Path, columns: list[str]):
        self.jsonl = folder / METRICS_JSONL
        self.csv = folder / METRICS_CSV
        self.columns = columns

    def truncate_after(self, iteration: int) -> None:
        """Keeps the rows up to `iteration` (the last checkpoint's; 0 for a fresh start) and rewrites both
        logs from them: rows a kill left past the checkpoint would be written again, and a torn last line
        would have the next row appended to it."""
        rows = [r for r in self.read() if r["iteration"] <= iteration]
        atomic_text(self.jsonl, "".join(json.dumps(r) + "\n" for r in rows))
        self._rewrite_csv(rows)

    def append(self, row: dict) -> None:
        with naming(self.jsonl), open(self.jsonl, "a") as f:
            f.write(json.dumps(row) + "\n")
        new = not self.csv.exists()
        with naming(self.csv), open(self.csv, "a", newline="") as f:
            writer = csv.DictWriter(f, self.columns)
            if new:
                writer.writeheader()
            writer.writerow({k: ("" if row.get(k) is None else row[k]) for k in self.columns})

    def read(self) -> list[dict]:
        """The complete rows. A last line without its newline is a write a kill cut short, and is dropped."""
        if not self.jsonl.exists():
            return []
        text = self.jsonl.read_bytes().decode("utf-8", errors="replace")
        lines = text.split("\n")
        lines.pop()  # "" after the last newline, or the torn line
        rows = []
        for number, line in enumerate(lines, start=1):
            try:
                row = json.loads(line)
            except ValueError:
                row = None
            if not isinstance(row, dict) or not isinstance(row.get("iteration"), int):
                raise RunFolderError(f"{self.jsonl}:{number}: not a metrics row (no interrupted run leaves "
                                     f"this); restore the file, or start the run again in another --out")
            rows.append(row)
        return rows

    def _rewrite_csv(self, rows: list[dict]) -> None:
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, self.columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: ("" if row.get(k) is None else row[k]) for k in self.columns})
        atomic_text(self.csv, buffer.getvalue())
