"""What runs inside a LocalPool worker: one EvaluationContext, compiled once, fed from shared memory.

The board is float64: [version, one published flag per side, then per side in the pool's order: centre, σ].
A chunk of jobs names the version it was published under; a worker copies the distributions out when
the version changes.
"""

from __future__ import annotations

from multiprocessing import shared_memory

import numpy as np

from swarm_evolve.evaluate.context import EvaluationContext, run_jobs
from swarm_evolve.evaluate.jobs import Distribution

_state: dict = {}


def board_size(sides: dict) -> int:
    return 1 + len(sides) + 2 * sum(layout.size for layout in sides.values())


def write_board(board: np.ndarray, sides: dict, version: int, distributions: dict) -> None:
    start = 1 + len(sides)
    for k, (side, layout) in enumerate(sides.items()):
        n, given = layout.size, distributions.get(side)
        board[1 + k] = given is not None
        if given is not None:
            board[start : start + n] = given.centre
            board[start + n : start + 2 * n] = np.broadcast_to(np.asarray(given.sigma, dtype=np.float64), (n,))
        start += 2 * n
    board[0] = version  # last: a worker that sees this version sees the whole publication


def read_board(board: np.ndarray, sides: dict) -> dict[str, Distribution]:
    out, start = {}, 1 + len(sides)
    for k, (side, layout) in enumerate(sides.items()):
        n = layout.size
        if board[1 + k]:
            out[side] = Distribution(board[start : start + n].copy(), board[start + n : start + 2 * n].copy())
        start += 2 * n
    return out


def init(sides: dict, shm_name: str, runner) -> None:
    from swarm_evolve.evaluate.parent_watch import exit_with_parent

    exit_with_parent()
    shm = shared_memory.SharedMemory(name=shm_name)
    _state.update(context=EvaluationContext(sides, runner), shm=shm, version=None,
                  board=np.ndarray((board_size(sides),), dtype=np.float64, buffer=shm.buf))


def run_chunk(version: int, jobs: list) -> list:
    context = _state["context"]
    if _state["version"] != version:
        board = _state["board"]
        if int(board[0]) != version:
            raise RuntimeError(f"parameter board holds version {int(board[0])}, the jobs expect {version}")
        context.distributions = read_board(board, context.sides)
        _state["version"] = version
    return run_jobs(context, jobs)
