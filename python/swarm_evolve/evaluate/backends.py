"""Which evaluator runs a training's episodes: `local` (LocalPool, this machine's processes) or `ray`
(RayPool on a Ray cluster or a local Ray instance; Ray is the optional extra `swarm-evolve[ray]`)."""

from __future__ import annotations

from collections.abc import Mapping

from swarm_evolve.evaluate.errors import EvaluatorError
from swarm_evolve.evaluate.local import LocalPool
from swarm_evolve.layout import Layout

BACKENDS = ("local", "ray")


def open_evaluator(backend: str, sides: Mapping[str, Layout], workers: int, runner=None, *, address: str = "",
                   deadline: float = 0.0):
    """The evaluator for `backend`; `address` and `deadline` (seconds, 0: none) are Ray's alone."""
    if backend == "local":
        if address or deadline:
            raise EvaluatorError("address and deadline need the ray backend")
        return LocalPool(sides, workers, runner)
    if backend == "ray":
        from swarm_evolve.evaluate.ray_pool import RayPool

        return RayPool(sides, workers, runner, address=address or None, deadline=deadline or None)
    raise EvaluatorError(f"unknown backend '{backend}'; expected one of {', '.join(BACKENDS)}")
