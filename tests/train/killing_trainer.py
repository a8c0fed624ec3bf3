"""Runs a training in this process and SIGKILLs itself at the N-th injected point inside a run-folder write.

The points lie in every write the trainer makes: before and after each rename, after each file is closed,
and inside its first write, once half of that has reached the file (a torn metrics line, or a temporary
file cut short: where inside a temporary file the kill comes makes no difference, it is never renamed). With
N past the last point the run completes and the number of points is printed, so a test can visit them all.

usage: python -m tests.train.killing_trainer OUT N [key=value ...]   (TrainConfig values, ints)
"""

from __future__ import annotations

import builtins
import os
import signal
import sys

from swarm_evolve import policy as policy_files
from swarm_evolve.train import TrainConfig, Trainer
from swarm_evolve.train import run_folder

_points = 0
_kill_at = -1


def point() -> None:
    global _points
    _points += 1
    if _points == _kill_at:
        os.kill(os.getpid(), signal.SIGKILL)


class _TornFile:
    """A file whose first write is split in two, with a point after the first half is flushed."""

    def __init__(self, f):
        self._f = f
        self._torn = False

    def write(self, data):
        if self._torn:
            return self._f.write(data)
        self._torn = True
        half = len(data) // 2
        self._f.write(data[:half])
        self._f.flush()
        point()
        self._f.write(data[half:])
        return len(data)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self._f.__exit__(*exc)
        point()

    def __getattr__(self, name):
        return getattr(self._f, name)


def _open(*args, **kwargs):
    return _TornFile(builtins.open(*args, **kwargs))


def _replace(src, dst, _real=os.replace):
    point()
    _real(src, dst)
    point()


def main(argv: list[str]) -> int:
    global _kill_at
    out, _kill_at = argv[0], int(argv[1])
    values = dict(kv.split("=", 1) for kv in argv[2:])
    mission = values.pop("mission")
    config = TrainConfig(mission=mission, out=out, **{k: int(v) if v.lstrip("-").isdigit() else float(v)
                                                      for k, v in values.items()})
    run_folder.open = _open      # metrics appends and atomic writes
    policy_files.open = _open    # best.npz and latest.npz
    os.replace = _replace        # every rename, Path.replace included
    Trainer(config, resume=os.path.isdir(out), progress=False).run()
    print(f"points {_points}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
