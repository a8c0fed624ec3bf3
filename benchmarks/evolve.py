"""Seconds per training iteration, split into episodes, optimizer update and dispatch, and the parallel
efficiency from 1 to 2 workers.

    .venv/bin/python benchmarks/evolve.py [--mission missions/base_attack.xml] [--population 300] [--json]
        [-O KEY.PATH=VALUE ...] [--workers 1 2]

The member is what `swarm-evolve` would train: the mission's `optimize` layout where it has one (so
`-O "optimize={weights: [{policy: attack, copies: per_agent}]}"` measures one network per attacker, 50
copies of the paper's network on base_attack), else its policy network's weights.

"episodes" is the episode compute time per worker (the sum of the workers' episode wall times divided by
the worker count); "dispatch" is the rest of the pool's wall time (sending seeds, the parameter board,
collecting results, idle workers at the end of a batch); "update" is the optimizer's tell. The first
iteration, which starts the worker processes, is not counted.
"""

from __future__ import annotations

import json
import resource
import time

import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve.evaluate import LocalPool, episode_seeds, noise_seed_sequence, population_distribution, population_jobs
from swarm_evolve.layout import training_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.optim import make_optimizer
from swarm_evolve.sim import Simulator

from bench_cli import run


def measure(spec, workers: int, population: int, iterations: int, algo: str) -> dict:
    sim = Simulator(spec)
    (name, info), = list(sim.policies.items())[:1]
    layout = training_layout(sim, name)
    optimizer = make_optimizer(algo, np.asarray(layout.initial(), dtype=np.float64),
                               population=population, sigma=0.02, lr=0.01)
    team = info.teams[0]
    rows = []
    with LocalPool({team: layout}, workers) as pool:
        for k in range(iterations + 1):
            start = time.perf_counter()
            population_k = optimizer.ask(noise_seed_sequence(0, k))
            seeds = [episode_seeds(0, k, i, 1) for i in range(len(population_k))]
            results = pool.evaluate(population_jobs(population_k, seeds, team),
                                    {team: population_distribution(population_k)})
            evaluated = time.perf_counter()
            optimizer.tell(population_k, np.array([r.mean_score(team) for r in results]))
            done = time.perf_counter()
            if k == 0:
                continue  # worker start-up
            episodes = sum(r.wall_time for r in results) / workers
            rows.append({"iteration": done - start, "episodes": episodes, "update": done - evaluated,
                         "dispatch": (evaluated - start) - episodes})
    figures = {key: float(np.mean([r[key] for r in rows])) for key in rows[0]}
    return {**figures, "parameters": layout.size}


def peak_rss_mib() -> dict:
    """Peak resident memory of this process (the optimizer) and of its largest worker, MiB."""
    kib = {who: resource.getrusage(who).ru_maxrss for who in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)}
    return {"optimizer_process": kib[resource.RUSAGE_SELF] / 1024, "largest_worker": kib[resource.RUSAGE_CHILDREN] / 1024}


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--population", type=int, default=300)
    parser.add_argument("--iterations", type=int, default=3)
    parser.add_argument("--algo", default="es")
    parser.add_argument("-O", "--override", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="mission override, as for swarm-run (repeatable)")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2], help="worker counts to measure")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if min(args.workers) < 1:
        parser.error(f"--workers must be at least 1, got {min(args.workers)}")
    spec = load_mission(args.mission, args.override)
    figures = {w: measure(spec, w, args.population, args.iterations, args.algo) for w in args.workers}
    efficiency = (figures[1]["iteration"] / (2 * figures[2]["iteration"])) if {1, 2} <= figures.keys() else None
    memory = peak_rss_mib()
    if args.json:
        print(json.dumps({"mission": spec.name, "population": args.population, "overrides": args.override,
                          "workers": figures, "parallel_efficiency_1_to_2": efficiency, "peak_rss_mib": memory}))
        return
    parameters = next(iter(figures.values()))["parameters"]
    print(f"{spec.name}{' with ' + ' '.join(args.override) if args.override else ''}: {parameters:,} parameters, "
          f"N={args.population}, {args.algo}, mean of {args.iterations} iterations after start-up")
    for w, f in figures.items():
        share = (f["update"] + f["dispatch"]) / f["iteration"] * 100
        print(f"  {w} worker(s): {f['iteration']:.3f} s/iteration = episodes {f['episodes']:.3f} + update "
              f"{f['update']:.4f} + dispatch {f['dispatch']:.4f}  (update+dispatch {share:.2f} %)")
    if efficiency is not None:
        print(f"  parallel efficiency 1 -> 2 workers: {efficiency * 100:.1f} %")
    print(f"  peak memory: optimizer process {memory['optimizer_process']:.0f} MiB, largest worker "
          f"{memory['largest_worker']:.0f} MiB")


if __name__ == "__main__":
    run(main)
