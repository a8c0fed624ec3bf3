"""A side of a training run: one team's member layout, its (blockwise) optimizer, its metrics and its
policy files. A solo run has one side, scored against the mission's own opponents; a co-evolution run has
one per team, paired by train/coevolve.py. The loop (train/loop.py) drives any number of them the same way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from swarm_evolve import policy as policy_files
from swarm_evolve.layout import Layout
from swarm_evolve.layout.files import load_member, save_member
from swarm_evolve.optim import Optimizer
from swarm_evolve.optim.behaviour import BaseFrame
from swarm_evolve.sim import PolicyInfo, Simulator
from swarm_evolve.train import run_folder as rf

# Per block, for layouts of several blocks (blockwise or not): the centre's norm and step, the sampling σ.
BLOCK_STATS = ("param_norm", "update_norm", "sigma_mean", "sigma_min", "sigma_max")
# What ranks best.npz (its metrics column), and how its metadata and the last line name it.
RULES = {"test_median": "best test median", "train_median": "best training median, no test yet"}


@dataclass
class Side:
    team: str                     # the evaluator's side, and the team whose score is its fitness
    layout: Layout
    network: PolicyInfo | None    # the policy network when the layout is that network alone: its files are policy files
    folder: Path                  # its metrics and policy files
    prefix: str                   # its checkpoint keys' prefix: "" alone, "TEAM/" beside other sides
    noise: Callable[[int], np.random.SeedSequence]  # iteration -> the seeds of its population's noise
    optimizer: Optimizer
    metrics: rf.MetricsLog
    best_score: float = -np.inf       # the median that ranked best.npz, by best_rule
    best_rule: str = "train_median"
    best_iteration: int | None = None  # None: not known (a run folder of an earlier version)
    last_row: dict | None = None
    last_test: tuple[int, float] | None = None  # (iteration, test median)
    block_slices: dict = field(default_factory=dict)
    behaviour_frame: BaseFrame | None = None  # where the optimizer's BC is positional (optim/behaviour.py)

    def ranks(self, iteration: int, fitness: np.ndarray, test_scores) -> bool:
        """Whether this iteration's mean becomes best.npz, by the rule: the best test median; until a test
        has ranked anything, the best training median. So the first test's mean replaces a training-ranked
        best whatever its median, and a run shorter than --test-every still keeps its best mean."""
        if test_scores is not None:
            median = float(np.median(test_scores))
            if self.best_rule != "test_median" or median > self.best_score:
                self.best_score, self.best_rule, self.best_iteration = median, "test_median", iteration
                return True
        elif self.best_rule == "train_median" and fitness.size and np.median(fitness) > self.best_score:
            self.best_score, self.best_iteration = float(np.median(fitness)), iteration
            return True
        return False

    def logged(self, row: dict) -> None:
        self.last_row = row
        if row.get("test_median") is not None:
            self.last_test = (row["iteration"], row["test_median"])

    def restore(self, rows: list[dict]) -> None:
        """After its checkpoint's best score is loaded: what follows from the metrics rows kept. The rule is
        the test median once any row has one; the best mean is the first whose median by the rule is the
        best score (the rule keeps the first of equal medians)."""
        for row in rows:
            self.logged(row)
        self.best_rule = "test_median" if self.last_test is not None else "train_median"
        self.best_iteration = next((r["iteration"] for r in rows if r.get(self.best_rule) == self.best_score), None)

    def best_record(self) -> dict:
        """What best.npz's metadata says of how it was chosen."""
        return {"rule": RULES[self.best_rule], "median": self.best_score, "iteration": self.best_iteration}

    def block_metrics(self, before: np.ndarray, sigma: np.ndarray) -> dict:
        """Each block's norms and the σ it sampled with this iteration (layouts of several blocks only)."""
        mean, sigma = self.optimizer.mean, np.broadcast_to(sigma, before.shape)
        row = {}
        for name, where in self.block_slices.items():
            row.update({f"{name}/param_norm": float(np.linalg.norm(mean[where])),
                        f"{name}/update_norm": float(np.linalg.norm(mean[where] - before[where])),
                        f"{name}/sigma_mean": float(np.mean(sigma[where])),
                        f"{name}/sigma_min": float(np.min(sigma[where])),
                        f"{name}/sigma_max": float(np.max(sigma[where]))})
        return row

    def save(self, name: str, metadata: dict) -> None:
        """Its mean as `name` (best.npz, latest.npz) in its folder: a policy file when it is one network,
        else a member file. Written to a temporary file and renamed, so a kill leaves the old file whole."""
        path = self.folder / name
        tmp = rf.temp_name(path)
        mean = self.optimizer.mean
        if self.network is not None:
            policy_files.save(tmp, mean.astype(np.float32), self.network.layers, self.network.activation,
                              metadata=metadata)
        else:
            save_member(tmp, self.layout, mean)
        tmp.replace(path)


def block_columns(layout: Layout) -> list[str]:
    return [f"{name}/{stat}" for name, _ in layout.slices() for stat in BLOCK_STATS] if len(layout.blocks) > 1 else []


def initial_vector(sim: Simulator, layout: Layout, network: PolicyInfo | None, init: str) -> np.ndarray:
    """Where a side starts: the file `init` (a member file, or a policy file of its network; PolicyError
    naming both layouts or shapes when it does not fit), else the layout's seeded initialisation."""
    if not init:
        return layout.initial()
    if network is None:
        return load_member(init, layout)
    return np.asarray(sim.resolve_policies({network.name: init})[network.name], dtype=np.float64)
