"""The shipped policy against the untrained one on held-out seeds (issue #17 §3), with its training record.

    .venv/bin/python benchmarks/shipped_policy.py [--policy policies/base_attack.npz] [--episodes 10]

Held-out: seeds from run seed 20170's test stream, which no training run of this repository uses.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from swarm_evolve import policy as policy_files
from swarm_evolve.evaluate import test_seeds
from swarm_evolve.sim import Simulator

from bench_cli import run


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy", default="policies/base_attack.npz")
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--episodes", type=int, default=10)
    args = parser.parse_args()
    meta = policy_files.load(args.policy).metadata
    print(json.dumps(meta, indent=1, sort_keys=True))
    sim, seeds = Simulator(args.mission), test_seeds(20_170, args.episodes)
    print("| policy | median score | quartiles | base hits per episode | shots per episode |\n|---|---|---|---|---|")
    for label, member in (("untrained", None), ("shipped", {"blue": args.policy})):
        results = sim.rollout([member] * len(seeds), seeds)
        scores = np.array([r.teams["blue"].score for r in results])
        hits = np.mean([r.teams["blue"].base_hits for r in results])
        shots = np.mean([r.teams["blue"].shots for r in results])
        q25, q75 = np.percentile(scores, [25, 75])
        print(f"| {label} | {np.median(scores):.2f} | {q25:.2f} to {q75:.2f} | {hits:.1f} | {shots:.1f} |", flush=True)


if __name__ == "__main__":
    run(main)
