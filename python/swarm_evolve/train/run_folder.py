"""The run folder: resolved mission and config, metrics, checkpoints and policy files.

Everything that must survive a crash is written to a temporary file in the same folder and renamed over
the old one (os.replace is atomic on POSIX), so a reader sees the old file or the new, never half. The
metrics logs are appended to instead; a kill can tear their last line or leave rows past the last
checkpoint, so every start rewrites them from the rows it keeps (`MetricsLog.truncate_after`).

One run writes a folder at a time: it holds an advisory lock on the folder's LOCK file while it runs
(`FolderLock`), which the kernel releases however the process ends, so a kill -9 leaves nothing stale.
"""

from __future__ import annotations

import contextlib
import csv
import fcntl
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
LOCK = ".swarm-evolve.lock"


class RunFolderError(ValueError):
    """A run folder's file is damaged in a way no kill of this program leaves, or a path the run would write
    lies outside its folder; the message says what to do."""


def side_folder(run: Path, name: str) -> Path:
    """The subfolder of the run folder `run` that side `name` (a team's name) writes: `run/name`, where
    `name` must be one plain folder name, so '../x', '/abs', 'blue/' or '.' never point elsewhere (or at
    another side's folder), whatever the mission reader let through."""
    bad = [c for c in ("/", "\\", "\0") if c in name]
    if not name or name in (".", "..") or bad:
        why = f"it holds {bad[0]!r}" if bad else "it is no folder name of its own"
        raise RunFolderError(f"team '{name}' cannot name its folder inside the run folder {run} ({why}); "
                             f"rename the team in the mission (letters, digits, '_', '-', '.')")
    return inside(run, run / name)


def inside(run: Path, path: Path) -> Path:
    """`path`, checked to lie inside the run folder `run` once links are followed; every side's folder and
    file is checked so (the run's own files have fixed names in `run` itself)."""
    root, where = Path(run).resolve(), Path(path).resolve()
    if root not in where.parents:
        raise RunFolderError(f"{path} lies outside the run folder {run} (it resolves to {where}); nothing is "
                             f"written there; remove the link or choose another --out")
    return Path(path)


def temp_name(path: Path) -> Path:
    return path.with_name(f".{path.name}.tmp")


def is_temp(path: Path) -> bool:
    return path.name.startswith(".") and path.name.endswith(".tmp")


def is_bookkeeping(path: Path) -> bool:
    """A file that is no part of a run: a temporary file a kill left, or the lock file."""
    return is_temp(path) or path.name == LOCK


class FolderLock:
    """The one-writer lock of a run folder: flock on its LOCK file, which names the holder's pid."""

    def __init__(self, folder: Path):
        self.path = Path(folder) / LOCK
        self.fd: int | None = None

    def __enter__(self) -> "FolderLock":
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)  # not inherited by the workers (PEP 446)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            os.close(fd)
            raise RunFolderError(f"{self.path.parent} is being written by another run (pid {holder}); wait for it "
                                 f"to end, or choose another --out") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        self.fd = fd
        return self

    def __exit__(self, *exc) -> None:
        os.close(self.fd)  # releases the lock; the file stays, naming the last holder
        self.fd = None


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

    def truncate_after(self, iteration: int) -> list[dict]:
        """Keeps the rows up to `iteration` (the last checkpoint's; 0 for a fresh start) and rewrites both
        logs from them: rows a kill left past the checkpoint would be written again, and a torn last line
        would have the next row appended to it. Returns the rows kept."""
        rows = [r for r in self.read() if r["iteration"] <= iteration]
        # A checkpoint at iteration k follows rows 1..k, one each, in order; anything else is no kill's
        # doing (two runs writing one folder, before runs took its lock), and no row says which is right.
        for expected, row in enumerate(rows, start=1):
            if row["iteration"] != expected:
                raise RunFolderError(f"{self.jsonl}: iteration {row['iteration']} where {expected} belongs (two "
                                     f"runs wrote this folder?); keep the rows of one run, or start again in "
                                     f"another --out")
        if len(rows) != iteration:
            raise RunFolderError(f"{self.jsonl} holds {len(rows)} rows up to the checkpoint's iteration "
                                 f"{iteration}; restore the file, or start again in another --out")
        atomic_text(self.jsonl, "".join(json.dumps(r) + "\n" for r in rows))
        self._rewrite_csv(rows)
        return rows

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
