"""The policy stage against the core's arithmetic peak (issue #21): achieved GFLOP/s at B = 1, 4 and 16
episodes per product, in fp32 and bf16, beside one core's measured fp32 and bf16 peaks; and whole
base_attack episodes per second at the same B, all in one run.

    .venv/bin/python benchmarks/roofline.py [--mission missions/base_attack.xml] [-O key.path=value ...]
        [--repeats 3] [--batches 1 4 16] [--json]

How it is measured (docs/performance.md):
  - columns: the mean number of agents the policy runs for per step of one recorded episode; at batch B
    the stage runs one product per layer over B times as many columns;
  - the policy stage at B is the bare batched forward over those columns (the stage itself only adds the
    column pointers; at B = 1 the profiled episode's policy stage is printed beside it as a check);
  - FLOPs are 2 * sum(in * out) per column, the network's multiply-adds without padding, biases or
    activations;
  - peaks are register-only microkernels of each kernel's instructions on one core
    (swarm_evolve._core._testing.peak_gflops): fp32 FMA, AVX-512 BF16 VDPBF16PS, AMX TDPBF16PS;
  - episodes per second: Simulator.rollout of B episodes with distinct seeds, B / CPU time (one thread).
Timed as benchmarks/cpu_timing.py says: pinned to one core (--core), this thread's CPU time, every figure
the best of --repeats windows, since the machine is shared.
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
from cpu_timing import pin

BATCHES = (1, 4, 16)


def _simulator(mission: str, overrides: list[str], precision: str) -> Simulator:
    # Every policy block of the mission gets the precision (base_attack has one).
    spec = load_mission(mission, overrides)
    extra = [f"policies.{i}.precision={precision}" for i in range(len(spec.policies))]
    return Simulator(load_mission(mission, overrides + extra))


def _flops_per_column(layers) -> int:
    return 2 * sum(a * b for a, b in zip(layers[:-1], layers[1:]))


def peaks(seconds: float = 0.2, repeats: int = 3) -> dict[str, float]:
    """One core's measured peak GFLOP/s per kernel present here."""
    kernels = ["fp32"]
    available = _core._testing.bf16_kernel()
    if available in ("avx512_bf16", "amx_bf16"):
        kernels.append("avx512_bf16")
    if available == "amx_bf16":
        kernels.append("amx_bf16")
    return {k: max(_core._testing.peak_gflops(k, seconds) for _ in range(repeats)) for k in kernels}


def roofline_figures(mission: str, overrides: list[str], repeats: int, batches=BATCHES) -> dict:
    sims = {p: _simulator(mission, overrides, p) for p in ("fp32", "bf16")}
    (name, info), = list(sims["fp32"].policies.items())[:1]
    params = np.asarray(sims["fp32"].initial_params(name), dtype=np.float32)
    kernel = {p: next(q for q in s.model.policies if q["name"] == name)["kernel"] for p, s in sims.items()}
    replay = sims["fp32"].run(policies={name: params}, record=True).replay
    steps = replay["alive"].shape[0] - 1
    agent_steps = int(replay["alive"][:-1][:, np.isin(replay["team"], info.teams)].sum())
    columns = max(1, round(agent_steps / steps))
    flops = _flops_per_column(info.layers)
    peak = peaks(repeats=repeats)
    out = {"mission": sims["fp32"].mission.name, "policy": name, "layers": list(info.layers), "steps": steps,
           "columns_per_episode": columns, "flops_per_column": flops, "peak_gflops": peak, "kernel": kernel,
           "stage": {}, "episodes": {}}
    for precision, sim in sims.items():
        profiled = [sim.run(policies={name: params}, profile=True) for _ in range(repeats)]
        out.setdefault("profiled_b1", {})[precision] = {
            "episode_s": min(sum(r.stage_seconds.values()) for r in profiled),
            "policy_s": min(r.stage_seconds["policy"] for r in profiled)}
        for b in batches:
            n = columns * b
            reps = max(1, steps // b)  # about one episode's worth of columns per timing
            seconds = min(_cpu_seconds(lambda: _core._testing.time_policy_forward(sim.model, name, params, n, reps))
                          for _ in range(repeats)) / reps
            gflops = flops * n / seconds * 1e-9
            ceiling = peak["fp32"] if kernel[precision] == "fp32" else peak[kernel[precision]]
            out["stage"].setdefault(precision, {})[b] = {
                "columns": n, "step_s": seconds, "policy_s_per_episode": seconds * steps / b, "gflops": gflops,
                "fraction_of_peak": gflops / ceiling}
            members = [{name: params}] * b
            seeds = list(range(1, b + 1))
            cpu = min(_cpu_seconds(lambda: sim.rollout(members, seeds)) for _ in range(repeats))
            out["episodes"].setdefault(precision, {})[b] = {"episodes_per_s": b / cpu}
    base_stage = out["stage"]["fp32"][batches[0]]["policy_s_per_episode"]
    base_eps = out["episodes"]["fp32"][batches[0]]["episodes_per_s"]
    top = batches[-1]
    out["targets"] = {
        "bf16_stage_speedup": base_stage / out["stage"]["bf16"][top]["policy_s_per_episode"],
        "bf16_episode_speedup": out["episodes"]["bf16"][top]["episodes_per_s"] / base_eps,
        "batch": top}
    return out


def _cpu_seconds(run) -> float:
    start = time.thread_time()
    run()
    return time.thread_time() - start


def print_roofline(r: dict) -> None:
    peak = r["peak_gflops"]
    print(f"{r['mission']}: policy '{r['policy']}' {'-'.join(map(str, r['layers']))}, "
          f"{r['columns_per_episode']} columns per episode, {r['steps']} steps, "
          f"{r['flops_per_column'] / 1e3:.1f} kFLOP per column")
    print("  one core's measured peak: " + ", ".join(f"{k} {v:.0f} GFLOP/s" for k, v in peak.items()))
    print(f"  kernels: fp32 -> {r['kernel']['fp32']}, bf16 -> {r['kernel']['bf16']}")
    print("  policy stage (bare batched forward per step):")
    print(f"    {'precision':<10}{'B':>4}{'columns':>9}{'ms/step':>9}{'s/episode':>11}{'GFLOP/s':>9}"
          f"{'of peak':>9}{'episodes/s':>12}")
    for precision, rows in r["stage"].items():
        for b, f in rows.items():
            eps = r["episodes"][precision][b]["episodes_per_s"]
            print(f"    {precision:<10}{b:>4}{f['columns']:>9}{f['step_s'] * 1e3:>9.3f}"
                  f"{f['policy_s_per_episode']:>11.4f}{f['gflops']:>9.1f}{f['fraction_of_peak'] * 100:>8.1f}%"
                  f"{eps:>12.2f}")
    for precision, f in r["profiled_b1"].items():
        print(f"  profiled B=1 episode (CPU), {precision}: {f['episode_s']:.3f} s, policy stage {f['policy_s']:.3f} s")
    t = r["targets"]
    print(f"  bf16 policy stage at B={t['batch']} vs fp32 at B=1: {t['bf16_stage_speedup']:.2f}x faster (target >= 4x)")
    print(f"  bf16 episodes/s at B={t['batch']} vs fp32 at B=1: {t['bf16_episode_speedup']:.2f}x (target >= 2x)")


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--mission", default="missions/base_attack.xml")
    parser.add_argument("-O", "--override", action="append", default=[], metavar="KEY.PATH=VALUE",
                        help="mission override, as for swarm-run (repeatable)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--batches", type=int, nargs="+", default=list(BATCHES))
    parser.add_argument("--core", type=int, default=None, help="the core to pin to (default: the last allowed)")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    pin(args.core)
    r = roofline_figures(args.mission, args.override, args.repeats, tuple(args.batches))
    if args.json:
        print(json.dumps(r))
    else:
        print_roofline(r)


if __name__ == "__main__":
    run(main)
