"""What it costs the engine to write a member's gains into an episode, against compiling the mission again
(how gains reached the engine before; issue #11 §4). Both are timed in the same run.

    .venv/bin/python benchmarks/gains.py [--mission missions/base_attack.xml] [--repeats 2000]

The gains are every tunable parameter of the first entity group's controller, set 1 % and 2 % off the
mission's values in turn; the engine rebuilds that plugin at every call.
"""

from __future__ import annotations

import time

from swarm_evolve.cli.common import Parser
from swarm_evolve import _core, registry
from swarm_evolve.sim import Simulator

from bench_cli import run


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("--repeats", type=int, default=2000)
    args = parser.parse_args()
    sim = Simulator(args.mission)
    controller = sim.mission.entities[0].controller
    tunable = [p.name for p in registry.find("controller", controller.name).params if p.tunable]
    members = [[(0, "controller", name, controller.params[name] * factor) for name in tunable]
               for factor in (1.01, 1.02)]
    data = _core.Data(sim.model)
    started = time.perf_counter()
    for k in range(args.repeats):
        data.set_gains(members[k % 2])
    per_call = (time.perf_counter() - started) / args.repeats
    compiles = max(1, args.repeats // 100)
    started = time.perf_counter()
    for _ in range(compiles):
        Simulator(sim.mission)
    per_compile = (time.perf_counter() - started) / compiles
    print(f"{args.mission}: {len(tunable)} gains of {controller.name}")
    print(f"  written into an episode by the engine (Data.set_gains): {per_call * 1e6:.1f} µs")
    print(f"  compiling the mission again: {per_compile * 1e3:.2f} ms")


if __name__ == "__main__":
    run(main)
