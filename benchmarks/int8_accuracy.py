"""The int8 policy's accuracy budget (issue #30 §3): the largest output difference from fp32 on observations
recorded from real episodes, and the test scores of a policy run in both precisions.

    .venv/bin/python benchmarks/int8_accuracy.py [--mission missions/base_attack.xml] [--episodes 3]
        [--every 10] [--policy FILE.npz] [--test-episodes 10]

As benchmarks/bf16_accuracy.py, with `precision: int8` (weights per output row in int8, each layer's inputs
per column in 7 bits; docs/performance.md): observations from every `--every`-th step of `--episodes` fp32
episodes (seeds 1, 2, ...), the network (the initial parameters, or --policy, e.g. the shipped
policies/base_attack.npz) in fp32 and int8 on those columns, then the same parameters on test seeds 1000,
1001, ... in each precision.
"""

from __future__ import annotations

from bench_cli import run
from bf16_accuracy import compare


def main() -> None:
    compare("int8", __doc__.splitlines()[0])


if __name__ == "__main__":
    run(main)
