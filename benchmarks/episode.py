"""One base_attack episode against one core's fp32 FMA peak, measured in the same run (issue #30): the
peak, each stage's CPU seconds and share, the policy stage's fraction of the peak, the episode against the
FMA floor of its policy arithmetic, lockstep rollouts of B episodes against B = 1, and the bf16 and int8 rows.

    .venv/bin/python benchmarks/episode.py [--mission missions/base_attack.xml] [-O key.path=value ...]
        [--windows 5] [--core N] [--save FILE.json] [--baseline FILE.json] [--scaling] [--json]

How it is measured (benchmarks/cpu_timing.py, docs/performance.md): the process pins itself to one core
(--core, default the last it may use; the same as running it under `taskset -c N`), every figure is this
thread's CPU time, and each is the best of --windows windows with the spread (worst over best) beside it.
  - peak: _core._testing.peak_gflops("fp32"): independent vector FMA chains in registers;
  - FLOPs: 2 * sum(in * out) per agent-step of the policy (the network's multiply-adds, no padding, bias
    or activation), times the agent-steps the policy ran for in the episode (recorded once);
  - the FMA floor: those FLOPs at the peak, the least CPU time the policy arithmetic can take;
  - the episode: Simulator.run without profiling; the stages: Simulator.run(profile=True), whose stage
    clocks are the thread's CPU time too (engine/cpu_clock.h);
  - bare forward: _core._testing.time_policy_forward over as many columns as the episode's mean live
    agents, and over the 50 of a full team;
  - rollouts: the same 16 seeds as 16 / B lockstep rollouts of B episodes (Simulator.rollout), of one
    member and of 16 distinct members (a training iteration's case);
  - bf16 and int8: the same episode with every policy block's precision set, its policy stage, and the
    bare forward over the episode's mean live columns against fp32's; an int8 episode flies differently
    (other commands), so its stages other than the policy do other work than fp32's.
--save writes the figures as JSON; --baseline reads such a file (an earlier commit's run) and prints each
stage against it. --scaling adds the cost per agent-step as teams grow to 2,000 agents (slow).
"""

from __future__ import annotations

import json
import time

import numpy as np

from swarm_evolve.cli.common import Parser
from swarm_evolve.evaluate.context import ROLLOUT_BATCH
from swarm_evolve import _core
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

from bench_cli import run
from cpu_timing import Spread, cpu_windows, fp32_peak, pin

BATCHES = (1, 4, 16)
TEAM_SIZES = (100, 500, 2000)
OTHER_STAGES = ("sense", "control", "motion", "interactions")
# Targets (issue #30 §2).
POLICY_FRACTION_TARGET = 0.85
OTHER_STAGE_TARGET = 0.5
FLOOR_RATIO_TARGET = 1.6
INT8_EPISODE_TARGET = 1.7  # issue #30 §3: int8 episodes/s over fp32's


def _simulator(mission: str, overrides: list[str], precision: str = "fp32") -> Simulator:
    spec = load_mission(mission, overrides)
    extra = [f"policies.{i}.precision={precision}" for i in range(len(spec.policies))]
    return Simulator(load_mission(mission, overrides + extra))


def _flops_per_column(layers) -> int:
    return 2 * sum(a * b for a, b in zip(layers[:-1], layers[1:]))


def _spread(s: Spread) -> dict:
    return {"best": s.best, "worst": s.worst}


def forward_gflops(sim: Simulator, name: str, params, columns: int, passes: int, windows: int) -> dict:
    """The bare batched forward over `columns` columns, `passes` times per window: GFLOP/s, best and worst."""
    flops = _flops_per_column(sim.policies[name].layers) * columns * passes
    spread, _ = cpu_windows(windows, lambda: _core._testing.time_policy_forward(sim.model, name, params, columns, passes))
    return {"columns": columns, "gflops": flops / spread.best * 1e-9, "gflops_worst": flops / spread.worst * 1e-9}


def episode_figures(sim: Simulator, windows: int, peak: float) -> dict:
    (name, info), = list(sim.policies.items())[:1]
    params = np.asarray(sim.initial_params(name), dtype=np.float32)
    member = {name: params}
    replay = sim.run(policies=member, record=True).replay
    steps = replay["alive"].shape[0] - 1
    agent_steps = int(replay["alive"][:-1][:, np.isin(replay["team"], info.teams)].sum())
    flops = _flops_per_column(info.layers) * agent_steps
    episode, _ = cpu_windows(windows, lambda: sim.run(policies=member))
    _, profiled = cpu_windows(windows, lambda: sim.run(policies=member, profile=True))
    stages = {stage: {"best": min(r.stage_seconds[stage] for r in profiled),
                      "worst": max(r.stage_seconds[stage] for r in profiled)} for stage in profiled[0].stage_seconds}
    floor = flops / (peak * 1e9)
    mean_columns = max(1, round(agent_steps / steps))
    team = int(np.isin(replay["team"], info.teams).sum())
    return {"mission": sim.mission.name, "policy": name, "layers": list(info.layers), "agents": sim.n_agents,
            "steps": steps, "agent_steps": agent_steps, "flops": flops, "episode_s": _spread(episode),
            "stages_s": stages, "floor_s": floor, "episode_over_floor": episode.best / floor,
            "policy_fraction": flops / stages["policy"]["best"] * 1e-9 / peak,
            "forward": [forward_gflops(sim, name, params, c, steps, windows) for c in (mean_columns, team)]}


def batch_figures(sim: Simulator, windows: int, distinct: bool) -> dict:
    """Episodes per CPU second on the same 16 seeds, run as 16 / B rollouts of B episodes: of one member
    (the batch shares each product), or with `distinct` of 16 members (the initial policy plus seeded
    noise of ES's σ, as a training iteration evaluates them, each episode with weights of its own)."""
    name = next(iter(sim.policies))
    initial = np.asarray(sim.initial_params(name), dtype=np.float32)
    seeds = list(range(max(BATCHES)))
    noise = np.random.default_rng(0).standard_normal((len(seeds), initial.size)) if distinct else np.zeros((1, 1))
    members = [{name: (initial + 0.01 * noise[i]).astype(np.float32) if distinct else initial} for i in range(len(seeds))]

    def rollouts(batch: int) -> None:
        for first in range(0, len(seeds), batch):
            sim.rollout(members[first : first + batch], seeds[first : first + batch])

    out = {}
    for batch in BATCHES:
        spread, _ = cpu_windows(windows, lambda: rollouts(batch))
        out[batch] = {"episodes_per_s": len(seeds) / spread.best, "episodes_per_s_worst": len(seeds) / spread.worst}
    for batch in BATCHES:
        out[batch]["over_b1"] = out[batch]["episodes_per_s"] / out[1]["episodes_per_s"]
    return out


def paired_windows(windows: int, first, second) -> tuple[Spread, Spread]:
    """`first` then `second`, `windows` times over: each one's CPU seconds as a Spread. Alternating puts both
    under the same load, so their ratio holds on a shared machine better than two runs one after the other."""
    times: tuple[list, list] = ([], [])
    for _ in range(windows):
        for body, seconds in zip((first, second), times):
            start = time.thread_time()
            body()
            seconds.append(time.thread_time() - start)
    return tuple(Spread(min(t), max(t)) for t in times)


def precision_figures(fp32: Simulator, mission: str, overrides: list[str], windows: int, precision: str,
                      columns: int) -> dict:
    """One precision's episode, policy stage and bare forward, each timed alternately with fp32's."""
    sim = _simulator(mission, overrides, precision)
    name = next(iter(sim.policies))
    kernel = next(q for q in sim.model.policies if q["name"] == name)["kernel"]
    params = np.asarray(sim.initial_params(name), dtype=np.float32)
    member = {name: params}
    steps = sim.run(policies=member, record=True).replay["alive"].shape[0] - 1
    base, episode = paired_windows(windows, lambda: fp32.run(policies=member), lambda: sim.run(policies=member))
    runs: dict = {"fp32": [], precision: []}
    paired_windows(windows, lambda: runs["fp32"].append(fp32.run(policies=member, profile=True)),
                   lambda: runs[precision].append(sim.run(policies=member, profile=True)))
    stages = {p: {stage: min(r.stage_seconds[stage] for r in rs) for stage in rs[0].stage_seconds}
              for p, rs in runs.items()}
    flops = _flops_per_column(sim.policies[name].layers) * columns * steps
    forward = [lambda s=s: _core._testing.time_policy_forward(s.model, name, params, columns, steps) for s in (fp32, sim)]
    base_forward, own_forward = paired_windows(windows, *forward)
    return {"kernel": kernel, "steps": steps, "episode_s": _spread(episode), "fp32_episode_s": _spread(base),
            "policy_s": stages[precision]["policy"], "fp32_policy_s": stages["fp32"]["policy"],
            "stages_s": stages[precision], "fp32_stages_s": stages["fp32"],
            "forward": {"columns": columns, "gflops": flops / own_forward.best * 1e-9,
                        "fp32_gflops": flops / base_forward.best * 1e-9}}


def scaling_figures(mission: str, overrides: list[str], windows: int) -> dict:
    """Without the MLP, the CPU cost per agent-step as both teams grow at the paper's spawn density (spawn
    boxes stretched along y), 20 s episodes."""
    base = load_mission(mission, overrides)
    counts = {e.team: e.count for e in base.entities}
    out = {}
    for n in TEAM_SIZES:
        sized = overrides + ["run.duration=20"]
        for i, entity in enumerate(base.entities):
            lo, hi = entity.spawn.y
            middle, half = (lo + hi) / 2, (hi - lo) / 2 * n / counts[entity.team]
            sized += [f"entities.{i}.count={n}", f"entities.{i}.spawn.y=[{middle - half},{middle + half}]"]
        sim = Simulator(load_mission(mission, sized))
        spread, profiled = cpu_windows(windows, lambda: sim.run(profile=True))
        agent_steps = int(sim.run(record=True).replay["alive"][:-1].sum())
        without_mlp = spread.best - min(r.stage_seconds["policy"] for r in profiled)
        out[n] = {"agent_steps": agent_steps, "episode_s": spread.best,
                  "us_per_agent_step_without_mlp": without_mlp / agent_steps * 1e6}
    return out


def print_figures(r: dict, baseline: dict | None) -> None:
    e, peak = r["episode"], r["peak_gflops"]
    print(f"pinned to core {r['core']}; CPU time of this thread, best of {r['windows']} windows "
          f"(spread: worst over best); other processes on the machine still share caches and clock")
    print(f"fp32 FMA peak: {peak['best']:.1f} GFLOP/s (worst window {peak['worst']:.1f})")
    print(f"{e['mission']}: policy '{e['policy']}' {'-'.join(map(str, e['layers']))}, {e['agents']} agents, "
          f"{e['steps']} steps, {e['agent_steps']} agent-steps of the policy, {e['flops'] / 1e9:.2f} GFLOP")
    ep = e["episode_s"]
    print(f"  episode {ep['best'] * 1e3:.1f} ms (spread {ep['worst'] / ep['best'] - 1:.0%}), FMA floor "
          f"{e['floor_s'] * 1e3:.1f} ms")
    base_stages = baseline["episode"]["stages_s"] if baseline else None
    # Shares of the profiled episode: its stage clocks (two system calls a stage and step) add to it.
    profiled = sum(s["best"] for s in e["stages_s"].values())
    print(f"    {'stage':<13}{'ms':>8}{'spread':>8}{'share':>8}" + (f"{'baseline':>10}{'ratio':>7}" if baseline else ""))
    for stage, s in e["stages_s"].items():
        line = (f"    {stage:<13}{s['best'] * 1e3:8.1f}{s['worst'] / s['best'] - 1:8.0%}"
                f"{s['best'] / profiled:8.1%}")
        if base_stages:
            b = base_stages[stage]["best"]
            line += f"{b * 1e3:10.1f}{s['best'] / b if b else float('nan'):7.2f}"
        print(line)
    print(f"    {'(profiled)':<13}{profiled * 1e3:8.1f}")
    for f in e["forward"]:
        print(f"  bare forward, {f['columns']} columns: {f['gflops']:.1f} GFLOP/s ({f['gflops'] / peak['best']:.0%} "
              f"of peak; worst window {f['gflops_worst']:.1f})")
    for kind, b in r["batches"].items():
        print(f"  lockstep rollouts of {kind}, 16 seeds, episodes per CPU second:")
        for batch, f in b.items():
            print(f"    B = {batch:>2}: {f['episodes_per_s']:6.2f} (worst window {f['episodes_per_s_worst']:.2f})  "
                  f"{f['over_b1']:.2f}x B = 1")
    print("  other precisions, each timed alternately with fp32 (its figures in brackets):")
    for precision, f in r["precisions"].items():
        other = sum(s for stage, s in f["stages_s"].items() if stage != "policy")
        fp32_other = sum(s for stage, s in f["fp32_stages_s"].items() if stage != "policy")
        fw = f["forward"]
        print(f"  {precision} ({f['kernel']} kernel, {f['steps']} steps): episode {f['episode_s']['best'] * 1e3:.1f} ms "
              f"({f['fp32_episode_s']['best'] * 1e3:.1f}), {f['fp32_episode_s']['best'] / f['episode_s']['best']:.2f}x "
              f"fp32 episodes/s; policy stage {f['policy_s'] * 1e3:.1f} ms ({f['fp32_policy_s'] * 1e3:.1f}), "
              f"{f['fp32_policy_s'] / f['policy_s']:.2f}x; other stages {other * 1e3:.1f} ms ({fp32_other * 1e3:.1f})")
        print(f"    bare forward, {fw['columns']} columns: {fw['gflops']:.1f} GFLOP/s of network multiply-adds "
              f"({fw['fp32_gflops']:.1f}), {fw['gflops'] / fw['fp32_gflops']:.2f}x")
    if "scaling" in r:
        print("  CPU cost per agent-step without the MLP (20 s episodes, paper density):")
        for n, f in r["scaling"].items():
            print(f"    {n:>5} per team: {f['us_per_agent_step_without_mlp']:6.2f} us ({f['episode_s']:.2f} s)")
    print("targets (issue #30):")
    print(f"  policy stage, tanh included: {e['policy_fraction']:.0%} of the peak (target >= "
          f"{POLICY_FRACTION_TARGET:.0%})")
    print(f"  episode: {e['episode_over_floor']:.2f}x the FMA floor (target <= {FLOOR_RATIO_TARGET}x)")
    if base_stages:
        for stage in OTHER_STAGES:
            ratio = e["stages_s"][stage]["best"] / base_stages[stage]["best"]
            print(f"  {stage}: {ratio:.2f}x the baseline (target <= {OTHER_STAGE_TARGET}x)")
        now = sum(e["stages_s"][s]["best"] for s in OTHER_STAGES)
        then = sum(base_stages[s]["best"] for s in OTHER_STAGES)
        print(f"  {' + '.join(OTHER_STAGES)}: {now * 1e3:.1f} ms against {then * 1e3:.1f} ms, {now / then:.2f}x")
    # The evaluators batch only a member's own episodes (evaluate/context.py run_jobs).
    used = {"one member": f"the evaluators batch a member's episodes, up to B = {ROLLOUT_BATCH}",
            "16 members": "the evaluators run each member alone, B = 1"}
    for kind, b in r["batches"].items():
        worst = min(f["over_b1"] for f in b.values())
        print(f"  batched rollouts of {kind}: the slowest B is {worst:.2f}x B = 1 (target >= 1.00x where "
              f"batching is used; {used[kind]})")
    if "int8" in r["precisions"]:
        f = r["precisions"]["int8"]
        fp32_policy = f["fp32_policy_s"]
        profiled = sum(f["fp32_stages_s"].values())
        other = profiled - fp32_policy
        print(f"  int8: {f['fp32_episode_s']['best'] / f['episode_s']['best']:.2f}x fp32 episodes/s (target >= "
              f"{INT8_EPISODE_TARGET}x), its policy stage {fp32_policy / f['policy_s']:.2f}x as fast as fp32's")
        # Amdahl: with fp32's other stages unchanged, the policy stage the target needs.
        room = profiled / INT8_EPISODE_TARGET - other
        if room > 0:
            print(f"    with fp32's other stages ({other * 1e3:.1f} ms, {other / profiled:.0%} of its profiled "
                  f"episode) that needs a policy stage {fp32_policy / room:.1f}x as fast as fp32's")
        else:
            print(f"    out of reach: fp32's other stages alone ({other * 1e3:.1f} ms) exceed 1/{INT8_EPISODE_TARGET} "
                  f"of its profiled episode ({profiled * 1e3:.1f} ms)")


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("-O", "--override", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="mission override, as for swarm-run (repeatable)")
    parser.add_argument("--windows", type=int, default=5, help="timing windows per figure; the best is kept")
    parser.add_argument("--core", type=int, default=None, help="the core to pin to (default: the last allowed)")
    parser.add_argument("--save", metavar="FILE.json", help="write the figures as JSON")
    parser.add_argument("--baseline", metavar="FILE.json", help="an earlier --save, to print the stages against")
    parser.add_argument("--scaling", action="store_true", help="add the per-agent-step cost as teams grow (slow)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    if args.windows < 1:
        raise SystemExit("error: --windows must be at least 1")
    baseline = None
    if args.baseline:
        try:
            with open(args.baseline) as f:
                baseline = json.load(f)
        except (OSError, ValueError) as error:
            raise SystemExit(f"error: --baseline {args.baseline}: {error}") from None
    core = pin(args.core)
    peak = fp32_peak(args.windows)
    sim = _simulator(args.mission, args.override)
    r = {"core": core, "windows": args.windows, "peak_gflops": _spread(peak),
         "episode": episode_figures(sim, args.windows, peak.best),
         "batches": {"one member": batch_figures(sim, args.windows, distinct=False),
                     "16 members": batch_figures(sim, args.windows, distinct=True)},
         "precisions": {}}
    columns = r["episode"]["forward"][0]["columns"]
    for p in ("bf16", "int8"):
        r["precisions"][p] = precision_figures(sim, args.mission, args.override, args.windows, p, columns)
    if args.scaling:
        r["scaling"] = scaling_figures(args.mission, args.override, args.windows)
    if args.save:
        with open(args.save, "w") as f:
            json.dump(r, f, indent=1)
    if args.json:
        print(json.dumps(r))
    else:
        print_figures(r, baseline)


if __name__ == "__main__":
    run(main)
