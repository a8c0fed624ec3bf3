"""What a worker pays to rebuild the Deep GA's genomes from their seed chains, with and without the
worker's cache of decoded genomes (evaluate/chain_cache.py), by CPU time on one pinned core:

    .venv/bin/python benchmarks/ga_decode.py [--params 71003] [--population 300] [--generations 150]
                                             [--workers 2] [--core N]

A GA of `--population` members over `--params` parameters runs `--generations` generations on random
fitness (no episodes: only the chains matter). Each generation's members are dealt at random to
`--workers` workers, and worker 0 rebuilds its share through its own cache, as a LocalPool worker does.
At the last generation the script prints, for worker 0's share, the CPU milliseconds per member and the
noise draws per member, from the cache and from θ_0 (make_chain_member), and checks they give the same bits.
"""

from __future__ import annotations

import time

import numpy as np

import swarm_evolve.optim.population as population
from swarm_evolve.cli.common import Parser
from swarm_evolve.evaluate.chain_cache import ChainCache
from swarm_evolve.optim import make_chain_member, make_optimizer

from cpu_timing import pin


def main() -> None:
    parser = Parser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--params", type=int, default=71_003, help="parameters (default: the paper's network)")
    parser.add_argument("--population", type=int, default=300)
    parser.add_argument("--generations", type=int, default=150)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--core", type=int, default=None, help="the core to pin to (default: the last allowed)")
    args = parser.parse_args()
    for name in ("params", "population", "generations", "workers"):
        if getattr(args, name) < 1:
            parser.error(f"--{name} must be at least 1, got {getattr(args, name)}")
    core = pin(args.core)

    draws = [0]
    real_noise = population.make_noise

    def counted_noise(seed, size):
        draws[0] += 1
        return real_noise(seed, size)

    opt = make_optimizer("ga", np.zeros(args.params), population=args.population, sigma=0.02, lr=0.2,
                         candidates=10)
    cache, deal = ChainCache(), np.random.default_rng(0)
    fitness_rng = np.random.default_rng(1)
    for generation in range(args.generations):
        pop = opt.ask(np.random.SeedSequence([3, generation]))
        share = [chain for chain in pop.chains if deal.integers(args.workers) == 0]
        last = generation == args.generations - 1
        population.make_noise = counted_noise
        draws[0], start = 0, time.thread_time()
        cached = [cache.member(pop.center, pop.sigma, chain) for chain in share]
        cached_s, cached_draws = time.thread_time() - start, draws[0]
        if last:
            draws[0], start = 0, time.thread_time()
            fresh = [make_chain_member(pop.center, pop.sigma, chain) for chain in share]
            fresh_s, fresh_draws = time.thread_time() - start, draws[0]
        population.make_noise = real_noise
        opt.tell(pop, fitness_rng.standard_normal(len(pop)))

    same = all(np.array_equal(a, b) for a, b in zip(cached, fresh))
    n = max(len(share), 1)
    ages = [len(chain) for chain in share]
    print(f"GA, {args.params} parameters, N {args.population}, generation {args.generations}, worker 0 of "
          f"{args.workers} (core {core}): {len(share)} members, chains of {min(ages)}-{max(ages)} seeds")
    print(f"  from theta_0:     {fresh_s / n * 1e3:8.2f} ms CPU and {fresh_draws / n:6.1f} noise draws per member")
    print(f"  from its cache:   {cached_s / n * 1e3:8.2f} ms CPU and {cached_draws / n:6.1f} noise draws per member "
          f"({fresh_s / max(cached_s, 1e-12):.0f}x less CPU; {len(cache)} genomes kept)")
    print(f"  same bits: {'yes' if same else 'NO'}")
    if not same:
        raise SystemExit(1)


if __name__ == "__main__":
    main()
