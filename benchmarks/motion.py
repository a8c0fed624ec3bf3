"""Agent-steps per second of each motion model with its default controller, on one core.

    .venv/bin/python benchmarks/motion.py [--agents 1000] [--duration 30] [--repeats 3] [--json]

Each case is one group of N agents with the `straight` autonomy and no interactions, built from
tests/physics/missions/*.yaml with overrides; Simulator.run (one thread) is timed, reset included, and
the best of the repeats is kept. The disturbances are at their defaults (docs/models.md) (gust 1 m/s, actuator noise
2%) so the RNG draws are part of the cost; `--quiet-air` turns them off.
"""

from __future__ import annotations

import json
from pathlib import Path

from swarm_evolve.cli.common import Parser
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

MISSIONS = Path(__file__).resolve().parent.parent / "tests" / "physics" / "missions"

CASES = [  # (motion, controller, mission, spawn speed)
    ("fixed_wing_6dof", "fixed_wing_pid", "fixed_wing.yaml", 25),
    ("quadrotor", "quadrotor_pid", "quadrotor.yaml", 5),
    ("simple_aircraft", "simple_aircraft_pid", "fixed_wing.yaml", 25),
    ("simple_quadrotor", "simple_quadrotor_lqr", "quadrotor.yaml", 5),
]
NOISY = {"fixed_wing_6dof", "quadrotor"}


def measure(motion: str, controller: str, mission: str, speed: float, agents: int, duration: float,
            repeats: int, quiet_air: bool) -> dict:
    motion_spec = f"{{plugin: {motion}}}"
    if motion in NOISY and quiet_air:
        motion_spec = f"{{plugin: {motion}, gust_std: 0, actuator_noise: 0}}"
    spec = load_mission(MISSIONS / mission, [
        f"entities.0.count={agents}", f"entities.0.speed={speed}", "entities.0.spawn.x=[-3000, 3000]",
        "entities.0.spawn.y=[-3000, 3000]", "entities.0.spawn.z=[150, 250]", f"run.duration={duration}",
        f"entities.0.motion={motion_spec}", f"entities.0.controller={{plugin: {controller}}}",
        "entities.0.autonomy={plugin: straight}",
    ])
    sim = Simulator(spec)
    best = float("inf")
    steps = 0
    for r in range(repeats):
        result = sim.run(seed=r)
        best = min(best, result.wall_time)
        steps = result.steps
        nonfinite = sum(t.nonfinite for t in result.teams.values())
        if nonfinite:
            raise RuntimeError(f"{motion}: {nonfinite} agents went non-finite")
    return {"motion": motion, "controller": controller, "agents": agents, "steps": steps,
            "seconds": best, "agent_steps_per_s": agents * steps / best}


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--agents", type=int, default=1000)
    parser.add_argument("--duration", type=float, default=30.0, help="episode length, s (dt 0.1)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quiet-air", action="store_true", help="gust_std = actuator_noise = 0")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = [measure(*case, args.agents, args.duration, args.repeats, args.quiet_air) for case in CASES]
    if args.json:
        print(json.dumps(rows, indent=2))
        return
    print(f"{'motion':<18} {'controller':<22} {'agents':>6} {'steps':>6} {'seconds':>8} {'agent-steps/s':>14}")
    for r in rows:
        print(f"{r['motion']:<18} {r['controller']:<22} {r['agents']:>6} {r['steps']:>6} {r['seconds']:>8.3f} "
              f"{r['agent_steps_per_s']:>14,.0f}")


if __name__ == "__main__":
    main()
