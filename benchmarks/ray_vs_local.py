"""Episodes per second on Ray against LocalPool with equal workers, and Ray's per-iteration overhead.

    .venv/bin/python benchmarks/ray_vs_local.py [--mission missions/base_attack.xml] [--population 300]
        [--workers 2] [--iterations 2] [--json]

Both pools evaluate the same ES iterations (one episode per sample, run seed 0) and must return the same
results. Ray runs on a local instance of `--workers` CPUs started here. "overhead" is the driver's time
spent dispatching (ray.put of the distribution, submitting tasks) and gathering (fetching results) as a
fraction of the iteration's evaluation time; waiting for actors is not overhead. The first iteration,
which starts the workers and compiles the mission, is not counted.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from swarm_evolve.evaluate import LocalPool, episode_seeds, noise_seed_sequence, population_distribution, population_jobs
from swarm_evolve.evaluate.ray_pool import RayPool, import_ray
from swarm_evolve.layout import policy_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.optim import make_optimizer
from swarm_evolve.sim import Simulator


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


def measure(pool, work) -> tuple[dict, list]:
    seconds, episodes, overhead, results = 0.0, 0, 0.0, []
    for k, (jobs, distributions) in enumerate(work):
        start = time.perf_counter()
        out = pool.evaluate(jobs, distributions)
        elapsed = time.perf_counter() - start
        results.append([(r.index, r.scores) for r in out])
        if k == 0:
            continue  # start-up
        seconds += elapsed
        episodes += sum(len(j.seeds) for j in jobs)
        if isinstance(pool, RayPool):
            overhead += pool.last_call["dispatch_s"] + pool.last_call["gather_s"]
    return {"episodes_per_s": episodes / seconds, "overhead": overhead / seconds}, results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--population", type=int, default=300)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--iterations", type=int, default=2)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    sim = Simulator(load_mission(args.mission))
    sides = {info.teams[0]: policy_layout(sim, name) for name, info in list(sim.policies.items())[:1]}
    work = list(iterations(sim, args.population, args.iterations))
    with LocalPool(sides, args.workers) as pool:
        local, local_results = measure(pool, work)
    ray = import_ray()
    ray.init(num_cpus=args.workers, include_dashboard=False, logging_level="ERROR")
    try:
        with RayPool(sides, args.workers) as pool:
            on_ray, ray_results = measure(pool, work)
    finally:
        ray.shutdown()
    assert ray_results == local_results, "Ray and LocalPool gave different results"
    report = {"workers": args.workers, "population": args.population, "local": local, "ray": on_ray,
              "ray_over_local": on_ray["episodes_per_s"] / local["episodes_per_s"]}
    if args.json:
        print(json.dumps(report))
        return
    print(f"{args.mission}, N = {args.population}, {args.workers} workers, {args.iterations} iterations timed")
    print(f"  LocalPool  {local['episodes_per_s']:8.1f} episodes/s")
    print(f"  RayPool    {on_ray['episodes_per_s']:8.1f} episodes/s  ({100 * report['ray_over_local']:.1f} % of "
          f"LocalPool's; target >= 95 %)")
    print(f"  Ray overhead (dispatch + gathering): {100 * on_ray['overhead']:.2f} % of the iteration "
          f"(target <= 2 %)")


if __name__ == "__main__":
    main()
