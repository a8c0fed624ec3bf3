"""The tuning grid of issue #31 (docs/tuning.md): each algorithm's two main settings on base_attack_small at the
scale users train (N 300), every cell with the same episode budget, then each algorithm's best cells again
with more run seeds.

    .venv/bin/python benchmarks/tuning.py [--population 300] [--iterations 20] [--workers 2]

Stage 1 trains every cell once (run seed 1000); stage 2 trains each algorithm's --confirm best cells with
--confirm-seeds more run seeds (1001, ...). A cell is scored on its run's own test points (the mean policy's
test episodes, recorded in metrics.csv as it trains): the mean of `test_mean` over the test points of the
run's second half. The grid's run seeds are not the studies' (0, 1, 2), so its test episodes are never the
held-out episodes that report the studies' results, and choosing by them cannot favour those.

Cells run as swarm-evolve run folders under OUT/ALGO/CELL-seedS (learning.py's train: a finished one is only
read, and its metrics.csv is all a cell's score needs). Writes OUT/grid.md and prints it. The repository keeps
each cell's config.json, mission.yaml and metrics.csv (benchmarks/results/tuning), from which the same
command with --out benchmarks/results rewrites the same grid.md without training.
"""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
from learning import run_study, train
from swarm_evolve.cli.common import Parser

MISSION = "missions/base_attack_small.xml"
# Two settings per algorithm, each around today's default and about a factor 2-3 apart; six cells each.
GRID = {
    "es": {"sigma": [0.005, 0.01, 0.02], "lr": [0.003, 0.01]},          # perturbation σ x Adam step
    "cem": {"elite_frac": [0.1, 0.2, 0.4], "lr": [0.5, 1.0]},           # elite fraction x smoothing s
    "gass": {"lr": [0.5, 1.0], "beta": [2.0, 4.0, 8.0]},               # natural-gradient step α x shaping β
}
SETTINGS = ("sigma", "lr")  # TrainConfig fields; the rest are algorithm options
GRID_SEED = 1000


def cells(algo: str) -> list[dict]:
    names = list(GRID[algo])
    return [dict(zip(names, values)) for values in itertools.product(*GRID[algo].values())]


def tag(cell: dict) -> str:
    return "-".join(f"{k}{v:g}" for k, v in cell.items())


def late_test_mean(rows: list[dict]) -> float:
    """The cell's score: the mean policy's mean test score, averaged over the test points past half-way."""
    last = rows[-1]["iteration"]
    late = [r["test_mean"] for r in rows if r["test_mean"] is not None and r["iteration"] > last / 2]
    return float(np.mean(late))


def run_cell(args, algo: str, cell: dict, seed: int) -> float:
    settings = {k: v for k, v in cell.items() if k in SETTINGS}
    options = {k: v for k, v in cell.items() if k not in SETTINGS}
    rows = train(MISSION, Path(args.out) / algo / f"{tag(cell)}-seed{seed}", algo, seed, args.population,
                 args.iterations, 1, args.test_every, args.test_episodes, args.workers, final=False, options=options,
                 **settings)
    return late_test_mean(rows)


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=300)
    parser.add_argument("--iterations", type=int, default=20)
    parser.add_argument("--test-every", type=int, default=5)
    parser.add_argument("--test-episodes", type=int, default=20)
    parser.add_argument("--confirm", type=int, default=2, help="best cells per algorithm that stage 2 runs again")
    parser.add_argument("--confirm-seeds", type=int, default=2, help="more run seeds for each of those cells")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--algos", default="es,cem,gass")
    parser.add_argument("--out", default="runs/tuning")
    args = parser.parse_args()
    algos = args.algos.split(",")
    unknown = [a for a in algos if a not in GRID]
    if unknown:
        parser.error(f"--algos: no grid for {', '.join(unknown)}; expected some of {', '.join(GRID)}")
    # Stage 1 for every algorithm before stage 2 for any, so that a grid cut short has seen every cell once.
    first = {algo: [(cell, run_cell(args, algo, cell, GRID_SEED)) for cell in cells(algo)] for algo in algos}
    seeds = [GRID_SEED + 1 + k for k in range(args.confirm_seeds)]
    confirmed = {}
    for algo in algos:
        best = sorted(first[algo], key=lambda cs: -cs[1])[: args.confirm]
        confirmed[algo] = [(cell, [score] + [run_cell(args, algo, cell, s) for s in seeds]) for cell, score in best]
    lines = [f"{MISSION}: N {args.population} x {args.iterations} iterations = {args.population * args.iterations} "
             f"episodes per cell; a cell's score is the mean test score of the mean policy over its test points "
             f"past iteration {args.iterations // 2} ({args.test_episodes} test episodes every {args.test_every} "
             f"iterations); stage 1 run seed {GRID_SEED}, stage 2 adds {', '.join(map(str, seeds))}", ""]
    for algo in algos:
        names = list(GRID[algo])
        lines += [f"| {algo}: {' | '.join(names)} | score, seed {GRID_SEED} |", "|" + "---|" * (len(names) + 1)]
        lines += [f"| {' | '.join(f'{v:g}' for v in cell.values())} | {score:.2f} |" for cell, score in first[algo]]
        lines += ["", f"| {algo}: best cells | score per seed | mean |", "|---|---|---|"]
        for cell, scores in confirmed[algo]:
            lines.append(f"| {tag(cell)} | {', '.join(f'{s:.2f}' for s in scores)} | {np.mean(scores):.2f} |")
        winner = max(confirmed[algo], key=lambda cs: np.mean(cs[1]))[0]
        lines += ["", f"{algo} winner: {tag(winner)}", ""]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "grid.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    run_study(main)
