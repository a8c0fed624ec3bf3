"""Episodes per second on Ray against LocalPool with equal workers, and Ray's per-iteration overhead.

    .venv/bin/python benchmarks/ray_vs_local.py [--mission missions/base_attack.xml] [--population 300]
        [--workers 2] [--iterations 2] [--json]

Both pools evaluate the same ES iterations (one episode per sample, run seed 0) and must return the same
results. Ray runs on a local instance of `--workers` CPUs started here. Both pools are open together and
take turns, iteration by iteration (alternating which goes first), so that both see the same machine: on
a shared host the speed of a core drifts by several per cent within minutes. "overhead" is the driver's
time spent dispatching (ray.put of the distribution, submitting tasks) and gathering (fetching results)
as a fraction of the iteration's evaluation time; waiting for actors is not overhead. "busy" is the
workers' rollout time over workers x wall time: what the rest lost to idling at the end of an iteration.
The first iteration, which starts the workers and compiles the mission, is not counted.
"""

from __future__ import annotations

import json
import time

import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve.evaluate import LocalPool, episode_seeds, noise_seed_sequence, population_distribution, population_jobs
from swarm_evolve.evaluate.ray_pool import RayPool, import_ray
from swarm_evolve.layout import policy_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.optim import make_optimizer
from swarm_evolve.sim import Simulator

from bench_cli import run


def iterations(sim, population: int, count: int):
    """(jobs, distributions) of `count` + 1 ES iterations; the mean stays put, so both pools get the same."""
    (name, info), = list(sim.policies.items())[:1]
    team = info.teams[0]
    optimizer = make_optimizer("es", np.asarray(sim.initial_params(name), dtype=np.float64),
                               population=population, sigma=0.02, lr=0.01)
    for k in range(count + 1):
        asked = optimizer.ask(noise_seed_sequence(0, k))
        seeds = [episode_seeds(0, k, i, 1) for i in range(len(asked))]
        yield population_jobs(asked, seeds, team), {team: population_distribution(asked)}


def measure(pools: dict, work) -> tuple[dict, dict]:
    """Each pool's episodes/s, busy fraction and (Ray) overhead over the iterations after the first, and
    each pool's results; the pools take turns on every iteration."""
    totals = {name: dict(seconds=0.0, episodes=0, busy=0.0, overhead=0.0) for name in pools}
    results = {name: [] for name in pools}
    for k, (jobs, distributions) in enumerate(work):
        order = list(pools) if k % 2 == 0 else list(pools)[::-1]
        for name in order:
            pool = pools[name]
            start = time.perf_counter()
            out = pool.evaluate(jobs, distributions)
            elapsed = time.perf_counter() - start
            results[name].append([(r.index, r.scores) for r in out])
            if k == 0:
                continue  # start-up
            t = totals[name]
            t["seconds"] += elapsed
            t["episodes"] += sum(len(j.seeds) for j in jobs)
            t["busy"] += sum(r.wall_time for r in out) / pool.workers
            if isinstance(pool, RayPool):
                t["overhead"] += pool.last_call["dispatch_s"] + pool.last_call["gather_s"]
    rates = {name: {"episodes_per_s": t["episodes"] / t["seconds"], "busy": t["busy"] / t["seconds"],
                    "overhead": t["overhead"] / t["seconds"]} for name, t in totals.items()}
    return rates, results


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--population", type=int, default=300)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--iterations", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    sim = Simulator(load_mission(args.mission))
    sides = {info.teams[0]: policy_layout(sim, name) for name, info in list(sim.policies.items())[:1]}
    work = list(iterations(sim, args.population, args.iterations))
    ray = import_ray()
    ray.init(num_cpus=args.workers, include_dashboard=False, logging_level="ERROR")
    try:
        with LocalPool(sides, args.workers) as local_pool, RayPool(sides, args.workers) as ray_pool:
            rates, results = measure({"local": local_pool, "ray": ray_pool}, work)
    finally:
        ray.shutdown()
    assert results["ray"] == results["local"], "Ray and LocalPool gave different results"
    local, on_ray = rates["local"], rates["ray"]
    report = {"workers": args.workers, "population": args.population, "local": local, "ray": on_ray,
              "ray_over_local": on_ray["episodes_per_s"] / local["episodes_per_s"]}
    if args.json:
        print(json.dumps(report))
        return
    print(f"{args.mission}, N = {args.population}, {args.workers} workers, {args.iterations} iterations timed")
    print(f"  LocalPool  {local['episodes_per_s']:8.2f} episodes/s  (workers busy {100 * local['busy']:.1f} %)")
    print(f"  RayPool    {on_ray['episodes_per_s']:8.2f} episodes/s  (workers busy {100 * on_ray['busy']:.1f} %; "
          f"{100 * report['ray_over_local']:.1f} % of LocalPool's, target >= 95 %)")
    print(f"  Ray overhead (dispatch + gathering): {100 * on_ray['overhead']:.2f} % of the iteration "
          f"(target <= 2 %)")


if __name__ == "__main__":
    run(main)
