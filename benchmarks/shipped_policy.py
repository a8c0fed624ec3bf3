"""The shipped policy against the untrained one on held-out seeds (issue #17 §3), with its training record;
or several candidates for it, each a row.

    .venv/bin/python benchmarks/shipped_policy.py [--policy policies/base_attack.npz ...] [--episodes 10]

Held-out: seeds from run seed 20170's test stream, which no training run of this repository uses.
"""

from __future__ import annotations

import json

import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve import policy as policy_files
from swarm_evolve.evaluate import test_seeds
from swarm_evolve.evaluate.context import ROLLOUT_BATCH
from swarm_evolve.sim import Simulator

from bench_cli import run
from learning import bootstrap_ci


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy", action="append", help="a policy file (repeat to compare several; default "
                                                           "policies/base_attack.npz)")
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--episodes", type=int, default=10)
    args = parser.parse_args()
    policies = args.policy or ["policies/base_attack.npz"]
    for path in policies:
        print(path, json.dumps(policy_files.load(path).metadata, indent=1, sort_keys=True))
    sim, seeds = Simulator(args.mission), test_seeds(20_170, args.episodes)
    print("| policy | median score | quartiles | bootstrap 95 % CI of the median | base hits per episode "
          "| shots per episode |\n|---|---|---|---|---|---|")
    for label, member in (("untrained", None), *((path, {"blue": path}) for path in policies)):
        results = [r for b in range(0, len(seeds), ROLLOUT_BATCH)
                   for r in sim.rollout([member] * len(seeds[b:b + ROLLOUT_BATCH]), seeds[b:b + ROLLOUT_BATCH])]
        scores = np.array([r.teams["blue"].score for r in results])
        hits = np.mean([r.teams["blue"].base_hits for r in results])
        shots = np.mean([r.teams["blue"].shots for r in results])
        q25, q75 = np.percentile(scores, [25, 75])
        low, high = bootstrap_ci(scores, np.median)
        print(f"| {label} | {np.median(scores):.2f} | {q25:.2f} to {q75:.2f} | {low:.2f} to {high:.2f} | {hits:.1f} "
              f"| {shots:.1f} |", flush=True)


if __name__ == "__main__":
    run(main)
