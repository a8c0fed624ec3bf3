"""Issue #15's study: the paper's two future-work directions on base_attack_small, at equal episode budgets.

    .venv/bin/python benchmarks/future_work.py [--population 100] [--iterations 100] [--seeds 3] [--step 10]

Every arm trains the same mission, base_attack_small with its ten attackers declared as two groups of five
in the one spawn box (so a per-group layout has two roles to give networks to; the scenario is the same in
distribution), for the same number of episodes, with the run seeds 0.. shared between arms:

    shared      one network for all attackers, weights only, ES: the baseline
    gains-es    weights plus the attackers' autopilot gains (fixed_wing_pid's proportional gains), ES on both
    gains-gass  the same vector, ES on the weights and GASS (second-order, diagonal) on the gains
    roles       one network per group (two roles), ES
    per-agent   one network per attacker (ten copies), ES

Each run is a swarm-evolve run folder OUT/future/ARM-seedS, re-tabulated when it holds the finished run,
else trained there (learning.py's train: continued from a checkpoint, or from scratch); with --step K all
runs advance K iterations at a time. Writes
OUT/future/table.md (final test medians of the mean on each run seed's held-out test seeds, never used in
training, with a bootstrap 95 % interval of the mean over seeds) and OUT/future/curves.png (learning.py's
Fig. 4 layout), with a second table of each run's final mean on --final-episodes (100) held-out episodes.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from learning import final_test, run_study, train, untrained, wide_evaluation, write_results
from swarm_evolve.cli.common import Parser

BASE_MISSION = Path(__file__).resolve().parents[1] / "missions" / "base_attack_small.yaml"
# The autopilot's proportional gains, searched within [1/4, 4] of their defaults.
GAINS = ("heading_kp", "roll_kp", "altitude_kp", "pitch_kp", "speed_kp")
GAIN_RANGE = (0.25, 4.0)


def roles_mission(out: Path) -> Path:
    """base_attack_small with the attackers as two equal groups; written into the study's folder."""
    mission = yaml.safe_load(BASE_MISSION.read_text())
    mission["name"] = "base_attack_small_roles"
    attackers = next(e for e in mission["entities"] if e["team"] == "blue")
    half = attackers["count"] // 2
    split = [{**attackers, "count": half}, {**attackers, "count": attackers["count"] - half}]
    i = mission["entities"].index(attackers)
    mission["entities"][i : i + 1] = split
    path = out / "base_attack_small_roles.yaml"
    out.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(mission, sort_keys=False)
    if not path.exists() or path.read_text() != text:
        path.write_text(text)
    return path


def gain_defaults(mission: Path) -> dict[str, float]:
    from swarm_evolve.mission import load_mission

    group = next(g for g in load_mission(str(mission)).entities if g.team == "blue")
    return {name: float(group.controller.params[name]) for name in GAINS}


def arms(mission: Path) -> dict[str, dict]:
    """Each arm's TrainConfig settings: a mission override of its `optimize` section, and block settings."""
    defaults = gain_defaults(mission)
    gains = ", ".join(f"{{team: blue, slot: controller, param: {name}, min: {GAIN_RANGE[0] * value:g}, "
                      f"max: {GAIN_RANGE[1] * value:g}}}" for name, value in defaults.items())

    def optimize(weights: str, with_gains: bool = False) -> tuple[str, ...]:
        section = f"weights: [{weights}]" + (f", gains: [{gains}]" if with_gains else "")
        return (f"optimize={{team: blue, {section}}}",)

    # ES (and the gains' GASS) at the defaults these runs were trained with (issue #17's grid), stated so
    # they reproduce whatever the defaults are now.
    es = dict(sigma=0.01, lr=0.01)
    return {
        "shared": dict(**es),
        "gains-es": dict(**es, overrides=optimize("{policy: attack}", True)),
        "gains-gass": dict(**es, overrides=optimize("{policy: attack}", True), blocks={"gains": {"algo": "gass", "options": {"beta": 4.0}}}),
        "roles": dict(**es, overrides=optimize("{policy: attack, copies: per_group}")),
        "per-agent": dict(**es, overrides=optimize("{policy: attack, copies: per_agent}")),
    }


def main() -> None:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--population", type=int, default=100)
    parser.add_argument("--iterations", type=int, default=100)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--test-every", type=int, default=10)
    parser.add_argument("--test-episodes", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--step", type=int, help="advance all runs together, K iterations at a time")
    parser.add_argument("--arms", nargs="+", help="only these arms (default: all)")
    parser.add_argument("--out", default="runs/learning")
    parser.add_argument("--final-episodes", type=int, default=100,
                        help="held-out episodes per run seed for the final means' table (0: none)")
    args = parser.parse_args()
    if args.final_episodes < 0:
        parser.error(f"--final-episodes must be at least 0, got {args.final_episodes}")
    for name in ("population", "iterations", "seeds", "test_every", "test_episodes", "workers"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be at least 1, got {getattr(args, name)}")
    if args.step is not None and args.step < 1:
        parser.error(f"--step must be at least 1, got {args.step}")
    out = Path(args.out) / "future"
    mission = roles_mission(out)
    settings = arms(mission)
    unknown = set(args.arms or ()) - set(settings)
    if unknown:
        parser.error(f"no arm {', '.join(sorted(unknown))}; the arms are {', '.join(settings)}")
    chosen = [a for a in settings if not args.arms or a in args.arms]
    targets = sorted({*range(args.step, args.iterations, args.step), args.iterations}) if args.step else [args.iterations]
    runs: dict[str, list[list[dict]]] = {}
    for target in targets:
        runs = {}
        for arm in chosen:
            for seed in range(args.seeds):
                rows = train(str(mission), out / f"{arm}-seed{seed}", "es", seed, args.population, target, 1,
                             args.test_every, args.test_episodes, args.workers, **settings[arm])
                runs.setdefault(arm, []).append(rows)
                print(f"{arm} seed {seed}: {rows[-1]['iteration']} iterations, {rows[-1]['episodes']} episodes, "
                      f"final test median {final_test(rows):.2f}", flush=True)
    baseline = [untrained(str(mission), s, args.test_episodes, args.workers) for s in range(args.seeds)]
    header = (f"{mission.name} (base_attack_small, attackers as two groups of five): ES σ 0.01, Adam step 0.01, N "
              f"{args.population}, {args.iterations} iterations, {args.seeds} run seed(s) per arm, "
              f"{args.test_episodes} held-out test episodes per seed; gains {', '.join(GAINS)} in "
              f"[{GAIN_RANGE[0]:g}, {GAIN_RANGE[1]:g}] x default")
    wide = (wide_evaluation(out, str(mission), runs, args.seeds, args.final_episodes, args.workers,
                            args.iterations)
            if args.final_episodes else None)
    print(write_results(out, header, baseline, runs,
                        f"issue #15 on base_attack_small: N {args.population}, {args.seeds} seed(s) per arm", wide))


if __name__ == "__main__":
    run_study(main)
