"""Seconds per base_attack episode on one core, split by stage, against the floor of a bare batched MLP
forward of the same total size; episodes per second when B episodes run in lockstep (Simulator.rollout);
and the cost per agent-step, without the MLP, as the swarm grows.

    .venv/bin/python benchmarks/episode.py [--mission missions/base_attack.xml] [-O key.path=value ...]
        [--repeats 3] [--json]

Targets: the whole episode costs at most 1.5x the floor (the combat issue); B = 16 reaches 1.5x the
episodes/s of B = 1 (the engine-boundary issue); without the MLP the cost per agent-step grows by at most
1.5x from 100 to 2,000 agents per team.
The floor is `repeats x steps` forward passes over as many agents as the episode ran the policy for on
average. Scaling runs give each team N agents at the paper's spawn density (spawn boxes stretched
along y), 20 s long.
"""

from __future__ import annotations

import json
import time

import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve import _core
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

from bench_cli import run

TEAM_SIZES = (100, 500, 2000)
BATCHES = (1, 4, 16)


def best_of(repeats: int, run):
    results = [run() for _ in range(repeats)]
    return min(results, key=lambda r: r.wall_time)


def episode_figures(mission: str, overrides: list[str], repeats: int) -> dict:
    sim = Simulator(load_mission(mission, overrides))
    (name, info), = list(sim.policies.items())[:1]
    params = np.asarray(sim.initial_params(name), dtype=np.float32)
    # Timed as training runs it, without recording; the same episode (same seed) is then recorded once
    # to count the agent-steps the policy ran for.
    result = best_of(repeats, lambda: sim.run(policies={name: params}, profile=True))
    replay = sim.run(policies={name: params}, record=True).replay
    policy_agent_steps = int(replay["alive"][:-1][:, np.isin(replay["team"], info.teams)].sum())
    mean_batch = max(1, round(policy_agent_steps / result.steps))
    floor = min(_core._testing.time_policy_forward(sim.model, name, params, mean_batch, result.steps)
                for _ in range(repeats))
    return {"mission": sim.mission.name, "agents": sim.n_agents, "steps": result.steps,
            "episode_s": result.wall_time, "stages_s": result.stage_seconds, "mlp_floor_s": floor,
            "mean_policy_batch": mean_batch, "episode_over_floor": result.wall_time / floor}


def batch_figures(mission: str, overrides: list[str], repeats: int) -> dict:
    """Episodes per second of one member on the same 16 seeds, run as 16 / B rollouts of B episodes."""
    sim = Simulator(load_mission(mission, overrides))
    name = next(iter(sim.policies))
    member = {name: np.asarray(sim.initial_params(name), dtype=np.float32)}
    seeds = list(range(max(BATCHES)))
    out = {}
    for batch in BATCHES:
        best = best_cpu = float("inf")
        for _ in range(repeats):
            # The rollout runs on this thread, so its CPU time excludes the time a shared machine gives
            # to others (wall times there vary by 1.5x).
            start, start_cpu = time.perf_counter(), time.thread_time()
            for first in range(0, len(seeds), batch):
                chunk = seeds[first : first + batch]
                sim.rollout([member] * len(chunk), chunk)
            best = min(best, time.perf_counter() - start)
            best_cpu = min(best_cpu, time.thread_time() - start_cpu)
        out[batch] = {"episodes_per_s": len(seeds) / best, "episodes_per_cpu_s": len(seeds) / best_cpu}
    for batch in BATCHES:
        out[batch]["over_b1"] = out[batch]["episodes_per_s"] / out[1]["episodes_per_s"]
        out[batch]["cpu_over_b1"] = out[batch]["episodes_per_cpu_s"] / out[1]["episodes_per_cpu_s"]
    return out


def scaling_figures(mission: str, overrides: list[str], repeats: int) -> dict:
    base = load_mission(mission, overrides)
    counts = {e.team: e.count for e in base.entities}
    out = {}
    for n in TEAM_SIZES:
        sized = overrides + ["run.duration=20"]
        for i, entity in enumerate(base.entities):
            stretch = n / counts[entity.team]
            lo, hi = entity.spawn.y
            middle, half = (lo + hi) / 2, (hi - lo) / 2 * stretch
            sized += [f"entities.{i}.count={n}", f"entities.{i}.spawn.y=[{middle - half},{middle + half}]"]
        sim = Simulator(load_mission(mission, sized))
        result = best_of(repeats, lambda: sim.run(profile=True))
        agent_steps = int(sim.run(record=True).replay["alive"][:-1].sum())
        without_mlp = result.wall_time - result.stage_seconds["policy"]
        out[n] = {"agent_steps": agent_steps, "episode_s": result.wall_time,
                  "us_per_agent_step_without_mlp": without_mlp / agent_steps * 1e6,
                  "us_per_agent_step": result.wall_time / agent_steps * 1e6}
    return out


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("-O", "--override", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="mission override, as for swarm-run (repeatable)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    episode = episode_figures(args.mission, args.override, args.repeats)
    batches = batch_figures(args.mission, args.override, args.repeats)
    scaling = scaling_figures(args.mission, args.override, max(1, args.repeats - 1))
    growth = scaling[TEAM_SIZES[-1]]["us_per_agent_step_without_mlp"] / scaling[TEAM_SIZES[0]]["us_per_agent_step_without_mlp"]
    if args.json:
        print(json.dumps({"episode": episode, "batches": batches, "scaling": scaling, "growth_without_mlp": growth}))
        return
    print(f"{episode['mission']}: {episode['agents']} agents, {episode['steps']} steps, best of {args.repeats}")
    print(f"  episode {episode['episode_s']:.3f} s   MLP floor {episode['mlp_floor_s']:.3f} s "
          f"(batch {episode['mean_policy_batch']})   ratio {episode['episode_over_floor']:.2f}x (target <= 1.5x)")
    for stage, seconds in episode["stages_s"].items():
        print(f"    {stage:<13}{seconds:8.3f} s  {seconds / episode['episode_s'] * 100:5.1f} %")
    print("  lockstep rollouts of one member, 16 episodes, one core:")
    for batch, f in batches.items():
        print(f"    B = {batch:>2}: {f['episodes_per_s']:6.2f} episodes/s  {f['over_b1']:.2f}x B = 1;  "
              f"{f['episodes_per_cpu_s']:6.2f} per CPU second  {f['cpu_over_b1']:.2f}x"
              + ("  (target >= 1.5x)" if batch == max(BATCHES) else ""))
    print("  cost per agent-step (20 s episodes, paper density):")
    for n, f in scaling.items():
        print(f"    {n:>5} per team: {f['us_per_agent_step_without_mlp']:6.2f} us without MLP, "
              f"{f['us_per_agent_step']:6.2f} us with ({f['episode_s']:.2f} s)")
    print(f"  growth without MLP, {TEAM_SIZES[0]} -> {TEAM_SIZES[-1]} per team: {growth:.2f}x (target <= 1.5x)")


if __name__ == "__main__":
    run(main)
