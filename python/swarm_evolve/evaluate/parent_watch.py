"""Ending a pool worker when the process that started it dies.

A main process killed with -9 (or by the OOM killer) cannot shut its pool down. Its workers would wait on
a job queue that never delivers and keep the shared parameter board mapped, and the resource tracker,
which frees that board once nobody holds its pipe, would live on with them. On Linux the kernel sends
the worker SIGKILL when its parent exits (prctl PR_SET_PDEATHSIG); everywhere, a daemon thread also
polls the parent's pid, which covers other systems and a parent that died before prctl was called.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
import threading
import time

_PR_SET_PDEATHSIG = 1
POLL_SECONDS = 0.5


def exit_with_parent() -> None:
    """Call first thing in a worker. Also leaves Ctrl-C to the parent: the terminal sends SIGINT to the whole
    process group, and the parent's shutdown of the pool is what should end the worker."""
    # The pid the parent had when it started this process: if it died while this one was still importing,
    # getppid() already names whoever adopted us.
    started_by = multiprocessing.parent_process()
    parent = started_by.pid if started_by is not None else os.getppid()
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):
            pass  # the polling thread still ends the worker
    threading.Thread(target=_watch, args=(parent,), name="parent-watch", daemon=True).start()
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _watch(parent: int) -> None:  # also exits at once when the parent was gone before prctl
    while os.getppid() == parent:
        time.sleep(POLL_SECONDS)
    os._exit(1)  # no cleanup to run: the worker owns nothing the parent's tracker does not free
