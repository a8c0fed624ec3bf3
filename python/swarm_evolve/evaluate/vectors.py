"""`score_vectors(evaluator, side, vectors, seeds)`: N parameter vectors' fitness on any evaluator, in one
line, for an optimizer driven by hand (the training loop builds its jobs itself, to send seeds instead of
vectors):

    with LocalPool({"blue": policy_layout(sim, "attack")}, workers=2) as pool:
        fitness = score_vectors(pool, "blue", pop.members(), seeds=[1, 2])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from swarm_evolve.evaluate.jobs import EpisodeJob, ExplicitMember
from swarm_evolve.evaluate.protocol import Evaluator


def score_vectors(evaluator: Evaluator, side: str, vectors, seeds: Sequence[int], team: str | None = None) -> np.ndarray:
    """(N,) float64: each row of `vectors` (N, P), filling `side`, played on every seed in `seeds`; its
    fitness is the mean score of `team` (default: the team named like the side) over those episodes."""
    vectors = np.asarray(vectors, dtype=np.float64)
    if vectors.ndim != 2:
        raise ValueError(f"vectors has shape {vectors.shape}; expected (N, P), one row per member")
    seeds = tuple(int(s) for s in seeds)
    if not seeds:
        raise ValueError("give at least one seed")
    jobs = [EpisodeJob(i, side, ExplicitMember(row), seeds) for i, row in enumerate(vectors)]
    results = evaluator.evaluate(jobs)
    return np.array([result.mean_score(team or side) for result in results], dtype=np.float64)
