"""The tuning grid of issue #17 (docs/tuning.md): each algorithm's main settings on base_attack_small, every
cell with the same episode budget (N x iterations), scored by the mean's final test median on held-out seeds.

    .venv/bin/python benchmarks/tuning.py [--population 20] [--iterations 10] [--seeds 1] [--workers 2]

Cells run as swarm-evolve run folders under OUT/ALGO/... (learning.py's train: a finished one is only read). Writes OUT/grid.md and
prints it.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
from learning import final_test, run_study, train
from swarm_evolve.cli.common import Parser

MISSION = "missions/base_attack_small.xml"
# Values about a factor 2-3 apart around each default: wide enough to see a slope at a small budget.
GRID = {
    "es": {"sigma": [0.01, 0.02, 0.05], "lr": [0.01, 0.03]},
    "cem": {"elite_frac": [0.1, 0.2], "lr": [0.5, 1.0], "sigma": [0.02, 0.05]},
    "gass": {"lr": [0.5, 1.0], "beta": [4.0, 8.0], "gamma": [1e-8, 1.0]},
}
SETTINGS = ("sigma", "lr")  # TrainConfig fields; the rest are algorithm options


def cells(algo: str):
    names = list(GRID[algo])
    for values in itertools.product(*GRID[algo].values()):
        yield dict(zip(names, values))


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=20)
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--seeds", type=int, default=1)
    parser.add_argument("--test-episodes", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--algos", default="es,cem,gass")
    parser.add_argument("--out", default="runs/tuning")
    args = parser.parse_args()
    out = Path(args.out)
    lines = [f"{MISSION}: N {args.population} x {args.iterations} iterations = "
             f"{args.population * args.iterations} episodes per cell, {args.seeds} run seed(s), final test median "
             f"of the mean over {args.test_episodes} held-out episodes", ""]
    for algo in args.algos.split(","):
        names = list(GRID[algo])
        lines += [f"| {algo}: {' | '.join(names)} | test median per seed | mean |", "|" + "---|" * (len(names) + 2)]
        for cell in cells(algo):
            tag = "-".join(f"{k}{v:g}" for k, v in cell.items())
            scores = []
            for seed in range(args.seeds):
                settings = {k: v for k, v in cell.items() if k in SETTINGS}
                options = {k: v for k, v in cell.items() if k not in SETTINGS}
                rows = train(MISSION, out / algo / f"{tag}-seed{seed}", algo, seed, args.population,
                             args.iterations, 1, args.iterations, args.test_episodes, args.workers,
                             options=options, **settings)
                scores.append(final_test(rows))
            lines.append(f"| {' | '.join(f'{v:g}' for v in cell.values())} | "
                         f"{', '.join(f'{s:.2f}' for s in scores)} | {np.mean(scores):.2f} |")
            print(lines[-1], flush=True)
        lines.append("")
    (out / "grid.md").write_text("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    run_study(main)
