"""Env steps/s and agent steps/s of swarm_evolve.env.ParallelEnv with random actions, against the engine's own
per-step cost (`swarm-run`: Simulator.run of the mission as written), for the Python overhead; and the
vector form (VectorEnv, N episodes per engine call) against N separate ParallelEnvs stepped in turn.

    taskset -c 0 .venv/bin/python benchmarks/env_steps.py [--missions missions/base_attack_small.yaml ...]
        [--steps 3000] [--repeats 3] [--vector 8] [--json]

The vector comparison counts CPU time (time.process_time: one core, pinned with taskset), best of
--repeats windows, each of --steps steps of every one of the N episodes.

Target (issue #12): the env's per-step overhead, env step minus engine step, is at most 2x the engine's
step on base_attack. Random actions are drawn in one call per step and split per agent, as a batched
policy would hand them over; episodes are reset when they end, and resets are timed too.
"""

from __future__ import annotations

import json
import time

import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve.env import ParallelEnv, VectorEnv
from swarm_evolve.sim import Simulator

from bench_cli import run

MISSIONS = ("missions/base_attack_small.yaml", "missions/base_attack.xml")


def engine_step_s(mission: str, repeats: int) -> float:
    """Seconds per step of `swarm-run` on the mission as written (its neural policy, seeded weights)."""
    sim = Simulator(mission)
    best = min((sim.run(seed=1) for _ in range(repeats)), key=lambda r: r.wall_time)
    return best.wall_time / best.steps


def env_figures(mission: str, steps: int, repeats: int) -> dict:
    env = ParallelEnv(mission)
    rng = np.random.default_rng(0)
    best = None
    for _ in range(repeats):
        obs, _ = env.reset(seed=1)
        agent_steps = 0
        start = time.perf_counter()
        for _ in range(steps):
            if not env.agents:
                obs, _ = env.reset()
            draws = rng.uniform(-1.0, 1.0, (len(env.agents), 3))
            agent_steps += len(env.agents)
            obs, *_ = env.step(dict(zip(env.agents, draws)))
        seconds = time.perf_counter() - start
        if best is None or seconds < best[0]:
            best = (seconds, agent_steps)
    seconds, agent_steps = best
    engine = engine_step_s(mission, repeats)
    env_step = seconds / steps
    return {"mission": env.simulator.mission.name, "agents": env.simulator.n_agents,
            "controlled": len(env.possible_agents), "env_steps_per_s": steps / seconds,
            "agent_steps_per_s": agent_steps / seconds, "env_step_us": env_step * 1e6,
            "engine_step_us": engine * 1e6, "overhead_over_engine": (env_step - engine) / engine}


def vector_figures(mission: str, n_envs: int, steps: int, repeats: int) -> dict:
    """Agent steps per CPU second: one VectorEnv of n_envs episodes, against n_envs ParallelEnvs each
    stepped in turn (the same random actions, resets included)."""
    vector = VectorEnv(mission, n_envs)
    singles = [ParallelEnv(mission) for _ in range(n_envs)]
    n_agents = len(vector.possible_agents)
    rng = np.random.default_rng(0)
    draws = rng.uniform(-1.0, 1.0, (steps, n_envs, n_agents, 3))

    def run_vector():
        vector.reset(seed=1)
        count = 0
        for t in range(steps):
            count += int(vector.active().sum())
            vector.step(draws[t])
        return count

    def run_singles():
        for b, env in enumerate(singles):
            env.reset(seed=1 + b)
        count = 0
        for t in range(steps):
            for b, env in enumerate(singles):
                if not env.agents:
                    env.reset()
                count += len(env.agents)
                env.step({a: draws[t, b, env.possible_agents.index(a)] for a in env.agents})
        return count

    def best_rate(run_once):
        rates = []
        for _ in range(repeats):
            start = time.process_time()
            count = run_once()
            rates.append(count / (time.process_time() - start))
        return max(rates)

    vector_rate, singles_rate = best_rate(run_vector), best_rate(run_singles)
    return {"mission": vector.simulator.mission.name, "n_envs": n_envs, "controlled": n_agents,
            "vector_agent_steps_per_cpu_s": vector_rate, "separate_agent_steps_per_cpu_s": singles_rate,
            "speedup": vector_rate / singles_rate}


def main(argv=None) -> None:
    parser = Parser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--missions", nargs="+", default=list(MISSIONS))
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--vector", type=int, default=8, metavar="N",
                        help="episodes of the vector form, against N separate envs (0: skip)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    figures = [env_figures(m, args.steps, args.repeats) for m in args.missions]
    vectors = [vector_figures(m, args.vector, args.steps, args.repeats) for m in args.missions] if args.vector else []
    if args.json:
        print(json.dumps({"env": figures, "vector": vectors}, indent=2))
        return
    for f in figures:
        print(f"{f['mission']}: {f['agents']} agents, {f['controlled']} controlled")
        print(f"  env   {f['env_steps_per_s']:9.0f} steps/s  {f['agent_steps_per_s']:10.0f} agent steps/s  "
              f"{f['env_step_us']:8.1f} us/step")
        print(f"  engine (swarm-run)                             {f['engine_step_us']:8.1f} us/step")
        print(f"  overhead (env - engine) / engine: {f['overhead_over_engine']:.2f}x  (target <= 2x on base_attack)")
    for v in vectors:
        print(f"{v['mission']}: vector form of {v['n_envs']} episodes, {v['controlled']} controlled agents each "
              f"(CPU time)")
        print(f"  VectorEnv          {v['vector_agent_steps_per_cpu_s']:10.0f} agent steps per CPU s")
        print(f"  {v['n_envs']} ParallelEnvs     {v['separate_agent_steps_per_cpu_s']:10.0f} agent steps per CPU s")
        print(f"  speed-up {v['speedup']:.2f}x")


if __name__ == "__main__":
    run(main)
