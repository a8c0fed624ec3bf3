"""What a killed LocalPool leaves in shared memory, and removing it at the next start.

A pool holds one shared-memory segment (the parameter board, `psm_*`) and, inside concurrent.futures,
five named semaphores (`sem.mp-*` in /dev/shm on Linux). Python's resource tracker removes them when the
pool's process dies, unless the tracker dies with it: killing the whole process group (`timeout -s KILL`,
a batch scheduler) ends both, and the names stay in /dev/shm until the machine restarts. So each pool
keeps a record of the names it holds, one small JSON file per pool in RECORDS (kept in /dev/shm itself,
so records and names share a lifetime), removed when the pool closes; every pool that starts removes
the names in the records of processes that are gone, and those records. By hand,
`python -m swarm_evolve.evaluate.leftovers` does the same (docs/training.md, "Cleaning up").
"""

from __future__ import annotations

import json
import multiprocessing.synchronize
import os
import tempfile
from pathlib import Path

import _multiprocessing
import _posixshmem

_SHM = Path("/dev/shm")
RECORDS = _SHM if _SHM.is_dir() else Path(tempfile.gettempdir())
_PREFIX = f"swarm_evolve-{os.getuid()}-"


def _started(pid: int) -> str:
    """When process `pid` started (clock ticks since boot, from /proc), so a reused pid is not taken for it;
    "" where /proc is absent (then a live pid counts as the same process)."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return ""
    return stat[stat.rindex(")") + 2 :].split()[19]  # field 22, counted after the command's parentheses


def _alive(pid: int, started: str) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process holds the pid
        return True
    return _started(pid) == started


def semaphore_names(*holders) -> list[str]:
    """The named semaphores among the attributes of `holders` (the executor's queues)."""
    return [value._semlock.name for holder in holders for value in vars(holder).values()
            if isinstance(value, multiprocessing.synchronize.SemLock) and value._semlock.name]


class Record:
    """The names one pool holds, written through to its record file."""

    def __init__(self, segment: str):
        pid = os.getpid()
        started = _started(pid)
        self.path = RECORDS / f"{_PREFIX}{pid}-{started or 0}.json"
        self.names = {"segment": segment, "semaphores": [], "pid": pid, "started": started}
        self._write()

    def semaphores(self, names: list[str]) -> None:
        self.names["semaphores"] = sorted(set(self.names["semaphores"]) | set(names))
        self._write()

    def _write(self) -> None:
        try:
            self.path.write_text(json.dumps(self.names))
        except OSError:
            pass  # no record: only the cleaning after a kill of the whole group is lost

    def remove(self) -> None:
        self.path.unlink(missing_ok=True)


def clean_dead() -> list[str]:
    """Removes the names recorded by pools whose process is gone, and their records; returns the names."""
    removed = []
    for path in RECORDS.glob(f"{_PREFIX}*.json"):
        try:
            names = json.loads(path.read_text())
            if _alive(int(names["pid"]), str(names["started"])):
                continue
            for name, unlink in [(names["segment"], _posixshmem.shm_unlink)] + [
                    (s, _multiprocessing.sem_unlink) for s in names["semaphores"]]:
                try:
                    unlink(name if name.startswith("/") else f"/{name}")
                    removed.append(name)
                except FileNotFoundError:
                    pass  # the resource tracker lived and removed it
            path.unlink(missing_ok=True)
        except (OSError, ValueError, KeyError, TypeError):
            continue  # a record being written, or not one of ours: left alone
    return removed


if __name__ == "__main__":  # by hand: python -m swarm_evolve.evaluate.leftovers
    gone = clean_dead()
    print(f"removed {len(gone)} name(s) left by killed runs" + (f": {', '.join(gone)}" if gone else ""))
