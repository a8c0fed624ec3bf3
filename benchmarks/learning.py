"""The learning studies of issues #17 and #31: ES, CEM, GASS, NSR-ES and the GA at equal episode budgets, with intervals over seeds.

    .venv/bin/python benchmarks/learning.py small [--workers 2]    # base_attack_small, N 300, 150 it., 3 seeds
    .venv/bin/python benchmarks/learning.py paper [--workers 2]    # base_attack (the paper's), N 300, 60 it.
    .venv/bin/python benchmarks/learning.py paper_seeds            # the same at the N 300 grid's defaults, 3 seeds
    .venv/bin/python benchmarks/learning.py families               # NSR-ES and the GA beside ES, CEM, GASS

Each run is a swarm-evolve run folder OUT/STUDY/ARM-seedS. A folder that holds the finished run (its
metrics.csv up to the iterations asked for, and its final mean, latest.npz) is only re-tabulated; any other
is trained: continued from the checkpoint an interrupted sitting left there (bit for bit), or, without one,
run again from scratch, which its seeds make the same bits on the same instruction set (_core.BUILD_ISA).
The repository keeps what the tables and figures are made from (config.json, mission.yaml, metrics.csv
and latest.npz), never a checkpoint, so a study is planned as whole runs that finish in one sitting.
--population, --iterations and --seeds shrink a study to what a machine can afford; the table says what
was run.
The small study adds ES with m = 3 episodes per sample and N/3 samples (the same episodes per iteration),
and ES at two other settings than its tuned defaults, to see whether its place at this budget is its tuning:
the paper's σ 0.02, and an Adam step 0.003, a third of the default. The paper study adds ES at that step.

Writes OUT/STUDY/curves.png in the paper's Fig. 4 layout (top: the perturbed members' scores, median with
the 25-75 % band; bottom: test scores of the mean; left x in iterations, right in episodes; one colour per
algorithm, each line the median over seeds) and OUT/STUDY/table.md: the final test median of the mean per
seed, on the run seed's held-out test seeds (never used in training), with a bootstrap 95 % interval of
the mean over seeds, beside the untrained policy on the same seeds; and the same for each run's final mean
over --final-episodes (100) held-out episodes of the same stream, where 10 test episodes (a base hit is
worth 50) cannot rank the arms.
"""

from __future__ import annotations

import csv
import json
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from swarm_evolve import policy as policy_files
from swarm_evolve.cli.common import Parser, UserError, guarded
from swarm_evolve.evaluate import EpisodeJob, ExplicitMember, LocalPool, test_seeds
from swarm_evolve.layout import policy_layout
from swarm_evolve.layout.files import load_member
from swarm_evolve.mission import load_mission
from swarm_evolve.optim import OPTIMIZERS
from swarm_evolve.sim import Simulator
from swarm_evolve.train import TrainConfig, Trainer
from swarm_evolve.train.loop import choose_target
from swarm_evolve.train import run_folder as rf


@dataclass(frozen=True)
class Arm:
    """One arm of a study: an algorithm, its episodes per sample m, and its settings: σ and lr (TrainConfig
    fields), algorithm options and mission overrides (`-O KEY=VALUE`, e.g. a network's precision). Every arm
    states them all, so that a run folder reproduces what it was trained with whatever the defaults are now;
    `name` names its run folders and its line."""
    name: str
    algo: str
    m: int = 1
    settings: tuple[tuple[str, float], ...] = ()
    options: tuple[tuple[str, object], ...] = ()
    overrides: tuple[str, ...] = ()


# The defaults of issue #17's grid (N 20), which the small and paper studies were trained with.
ES_17 = (("sigma", 0.01), ("lr", 0.01))
CEM_17, CEM_17_OPTIONS = (("sigma", 0.02), ("lr", 0.5)), (("elite_frac", 0.2),)
GASS_17, GASS_17_OPTIONS = (("sigma", 0.02), ("lr", 1.0)), (("beta", 4.0),)
# The defaults of issue #31's grid (N 300, docs/tuning.md).
ES_31 = (("sigma", 0.01), ("lr", 0.003))
CEM_31, CEM_31_OPTIONS = (("sigma", 0.02), ("lr", 1.0)), (("elite_frac", 0.1),)
GASS_31, GASS_31_OPTIONS = (("sigma", 0.02), ("lr", 1.0)), (("beta", 2.0),)
STUDIES = {
    "small": dict(mission="missions/base_attack_small.xml", population=300, iterations=150, seeds=3,
                  test_every=10, arms=(Arm("es", "es", settings=ES_17),
                                       Arm("cem", "cem", settings=CEM_17, options=CEM_17_OPTIONS),
                                       Arm("gass", "gass", settings=GASS_17, options=GASS_17_OPTIONS),
                                       Arm("es-m3", "es", m=3, settings=ES_17),
                                       Arm("es-sigma0.02", "es", settings=(("sigma", 0.02), ("lr", 0.01))),
                                       Arm("es-lr0.003", "es", settings=(("sigma", 0.01), ("lr", 0.003))))),
    # The paper ran ES with σ 0.02 (Sec. IV-A); the second ES arm takes the Adam step that did best in the
    # small study.
    "paper": dict(mission="missions/base_attack.xml", population=300, iterations=60, seeds=1,
                  test_every=5, arms=(Arm("es", "es", settings=(("sigma", 0.02), ("lr", 0.01))),
                                      Arm("cem", "cem", settings=CEM_17, options=CEM_17_OPTIONS),
                                      Arm("gass", "gass", settings=GASS_17, options=GASS_17_OPTIONS),
                                      Arm("es-lr0.003", "es", settings=(("sigma", 0.02), ("lr", 0.003))))),
    # Issue #31 §2: the paper's mission and scale with 3 run seeds, each algorithm at the defaults of the
    # N 300 grid (docs/tuning.md); ES's σ 0.01 is the grid's, not the paper's 0.02.
    "paper_seeds": dict(mission="missions/base_attack.xml", population=300, iterations=60, seeds=3,
                        test_every=5, arms=(Arm("es", "es", settings=ES_31),
                                            Arm("cem", "cem", settings=CEM_31, options=CEM_31_OPTIONS),
                                            Arm("gass", "gass", settings=GASS_31, options=GASS_31_OPTIONS))),
    # Issue #31 §3: the novelty-seeking ES and the Deep GA beside ES, CEM and GASS at the defaults of the
    # N 300 grid (docs/tuning.md); NSR-ES with its default behaviour, `position`.
    "families": dict(mission="missions/base_attack_small.xml", population=300, iterations=150, seeds=3,
                     test_every=10, arms=(Arm("es", "es", settings=ES_31), Arm("cem", "cem", settings=CEM_31,
                                                                              options=CEM_31_OPTIONS),
                                          Arm("gass", "gass", settings=GASS_31, options=GASS_31_OPTIONS),
                                          Arm("nsr_es", "nsr_es", settings=ES_31,
                                              options=(("agents", 3), ("k", 10), ("behaviour", "position"))),
                                          Arm("ga", "ga", settings=(("sigma", 0.02), ("lr", 0.2)),
                                              options=(("candidates", 10),)))),
    # Issue #30 §3: ES trains the network in the precision it flies in, int8 beside fp32, at equal episodes
    # (the table) and at equal wall-clock (the table's last section; meaningful on a quiet machine only).
    "precision": dict(mission="missions/base_attack_small.xml", population=300, iterations=150, seeds=3,
                      test_every=10, equal_wall_clock=True,
                      arms=(Arm("es", "es", settings=ES_31),
                            Arm("es-int8", "es", settings=ES_31, overrides=("policies.0.precision=int8",)))),
}
# One colour per algorithm, as in the paper's Fig. 4. A variant arm, known by its name's suffix, gets a
# line style of its own and, where it changes σ or the step, a colour of its own (None: its algorithm's),
# so that it can be told apart from the algorithm at its defaults.
COLOURS = {"es": "tab:blue", "cem": "tab:orange", "gass": "tab:green", "sep_cma": "tab:red", "nsr_es": "tab:brown",
           "ga": "tab:pink"}
VARIANTS = {"-m3": (None, "--"), "-sigma": ("tab:cyan", ":"), "-lr": ("tab:purple", "-."),
            "-int8": ("tab:olive", "--")}


def describe(arm: Arm) -> str:
    """The arm's settings for the table's header: σ, step and options, the defaults unless the arm sets them."""
    chosen = {**OPTIMIZERS[arm.algo].DEFAULTS, **dict(arm.settings)}
    options = "".join(f" {k} {v:g}" if isinstance(v, float) else f" {k} {v}" for k, v in arm.options)
    return (f"{arm.name} σ {chosen['sigma']:g} lr {chosen['lr']:g}{options}" + (f" m {arm.m}" if arm.m > 1 else "")
            + "".join(f" -O {o}" for o in arm.overrides))


def train(mission: str, folder: Path, algo: str, seed: int, population: int, iterations: int, m: int,
          test_every: int, test_episodes: int, workers: int, final: bool = True, overrides: tuple[str, ...] = (),
          **settings) -> list[dict]:
    """One run to `iterations` in `folder`; returns its rows up to there. A folder holding the finished run
    (metrics to `iterations` or beyond, and, unless `final` is False, its final mean) is only read; any
    other is trained, continued from its checkpoint or, with none, from scratch."""
    config = TrainConfig(mission=mission, out=str(folder), algo=algo, iterations=iterations,
                         population=population, workers=workers, seed=seed, episodes_per_sample=m,
                         test_every=test_every, test_episodes=test_episodes, overrides=overrides, **settings)
    # The Trainer checks that a folder which exists holds this run (its settings and mission).
    trainer = Trainer(config, resume=(folder / rf.CONFIG).exists(), progress=False)
    rows = read_metrics(folder)
    if not (rows and rows[-1]["iteration"] >= iterations and (not final or (folder / rf.LATEST).exists())):
        trainer.run()
        rows = read_metrics(folder)
    return [r for r in rows if r["iteration"] <= iterations]


def read_metrics(folder: Path) -> list[dict]:
    """A run's metrics.csv as rows of numbers (iteration and episodes integers, an empty cell None): the
    record a study keeps, the same values as metrics.jsonl (Python writes a float's shortest round trip)."""
    path = folder / rf.METRICS_CSV
    if not path.exists():
        return []
    with open(path, newline="") as f:
        return [{k: None if v == "" else int(v) if k in ("iteration", "episodes") else float(v) for k, v in row.items()}
                for row in csv.DictReader(f)]


def final_test(rows: list[dict]) -> float:
    return [r for r in rows if r["test_median"] is not None][-1]["test_median"]


def untrained(mission: str, seed: int, episodes: int, workers: int) -> float:
    """Test median of the network's seeded initialisation on run seed `seed`'s test seeds."""
    return float(np.median(untrained_scores(mission, seed, episodes, workers)))


def untrained_scores(mission: str, seed: int, episodes: int, workers: int) -> list[float]:
    sim = Simulator(load_mission(mission))
    (name, info), = list(sim.policies.items())[:1]
    layout = policy_layout(sim, name)
    return test_scores(info.teams[0], layout, layout.initial(), seed, episodes, workers)


def test_scores(team: str, layout, vector, seed: int, episodes: int, workers: int) -> list[float]:
    """`team`'s scores with member `vector` of `layout` on the first `episodes` test seeds of run seed `seed`."""
    with LocalPool({team: layout}, workers) as pool:
        job = EpisodeJob(0, team, ExplicitMember(np.asarray(vector, dtype=np.float64)),
                         tuple(test_seeds(seed, episodes)))
        return [float(x) for x in pool.evaluate([job])[0].scores[team]]


def held_out(folder: Path, seed: int, episodes: int, workers: int, iterations: int) -> list[float]:
    """Scores of a run's final mean (its latest.npz, whole layout) on the first `episodes` test seeds of run
    seed `seed`: the stream its test points draw from, which training never uses, but wider than their 10
    episodes, so that where the runs ended is compared on more than a few base hits. The run must have
    ended at `iterations`, the table's."""
    done = read_metrics(folder)[-1]["iteration"]
    if done != iterations:
        raise UserError(f"{folder} holds {done} iterations, so its latest.npz is the mean after {done}, not "
                        f"after the {iterations} asked for; ask for --iterations {done}, or use another --out")
    stored = json.loads((folder / "config.json").read_text())
    config = TrainConfig(mission=str(folder / "mission.yaml"), out=str(folder), policy=stored.get("policy", ""),
                         team=stored.get("team", ""))
    sim = Simulator(load_mission(config.mission))  # the run's own record, overrides applied
    target = choose_target(sim, config)
    latest = folder / rf.LATEST
    vector = policy_files.load(latest).params if target.network is not None else load_member(latest, target.layout)
    return test_scores(target.team, target.layout, vector, seed, episodes, workers)


def wide_evaluation(out: Path, mission: str, arms, seeds: int, episodes: int, workers: int, iterations: int):
    """write_results' `wide`: (episodes, {arm: each seed's scores}) of the untrained network and of every
    run's final mean, after `iterations`, on `episodes` held-out test episodes of each run seed
    (OUT/ARM-seedS are the runs)."""
    scores = {"untrained": [untrained_scores(mission, s, episodes, workers) for s in range(seeds)]}
    scores |= {arm: [held_out(out / f"{arm}-seed{s}", s, episodes, workers, iterations) for s in range(seeds)]
               for arm in arms}
    return episodes, scores


def bootstrap_ci(values, statistic=np.mean, resamples: int = 10_000, seed: int = 0) -> tuple[float, float]:
    """Percentile bootstrap 95 % interval of `statistic` (the mean over seeds, crude with 3 seeds and stated
    as such; or the median over episodes)."""
    values = np.asarray(values, dtype=np.float64)
    rng = np.random.default_rng(seed)
    resampled = statistic(values[rng.integers(0, values.size, size=(resamples, values.size))], axis=1)
    return float(np.percentile(resampled, 2.5)), float(np.percentile(resampled, 97.5))


def table_row(label: str, values: list[float]) -> str:
    low, high = bootstrap_ci(values)
    return f"| {label} | {', '.join(f'{v:.2f}' for v in values)} | {np.mean(values):.2f} | {low:.2f} to {high:.2f} |"


def progress_table(runs: dict[str, list[list[dict]]]) -> list[str]:
    """The test median of the mean at every test point, per arm: with one seed, with the quartiles of its
    test episodes; with several, each seed's median."""
    tested = sorted({(r["iteration"], r["episodes"]) for seeds in runs.values() for rows in seeds for r in rows
                     if r["test_median"] is not None})
    lines = ["| iterations (episodes per arm) | " + " | ".join(runs) + " |", "|---" * (len(runs) + 1) + "|"]
    for iteration, episodes in tested:
        cells = []
        for seeds in runs.values():
            found = [next((r for r in rows if r["iteration"] == iteration and r["test_median"] is not None), None)
                     for rows in seeds]
            if any(r is None for r in found):
                cells.append("not run")
            elif len(found) == 1:
                cells.append(f"{found[0]['test_median']:.1f} ({found[0]['test_q25']:.1f} to {found[0]['test_q75']:.1f})")
            else:
                cells.append(", ".join(f"{r['test_median']:.1f}" for r in found))
        lines.append(f"| {iteration} ({episodes:,}) | " + " | ".join(cells) + " |")
    return lines


def equal_wall_clock_lines(runs: dict[str, list[list[dict]]]) -> list[str]:
    """Per seed, every arm's test median at its last test point within the wall-clock of the quickest arm's
    whole run on that seed: the arms compared at an equal training time rather than equal episodes."""
    n_seeds = min(len(seeds) for seeds in runs.values())
    budgets = [min(seeds[s][-1]["wall_time"] for seeds in runs.values()) for s in range(n_seeds)]
    lines = ["At an equal wall-clock per seed (the quickest arm's run on that seed: "
             + ", ".join(f"{b:.0f} s" for b in budgets) + "), each arm's last test point within it:", "",
             "| arm | iterations per seed | test median per seed | mean | bootstrap 95 % CI of the mean |",
             "|---|---|---|---|---|"]
    for arm, seeds in runs.items():
        within = [[r for r in rows if r["test_median"] is not None and r["wall_time"] <= budget + 1e-9]
                  for rows, budget in zip(seeds, budgets)]
        if not all(within):
            lines.append(f"| {arm} | no test point within the budget on some seed | | | |")
            continue
        points = [rows[-1] for rows in within]
        row = table_row(arm, [p["test_median"] for p in points])
        lines.append(row.replace(f"| {arm} |", f"| {arm} | {', '.join(str(p['iteration']) for p in points)} |", 1))
    return lines


def write_results(out: Path, header: str, baseline: list[float], runs: dict[str, list[list[dict]]], title: str,
                  wide: tuple[int, dict[str, list[list[float]]]] | None = None, equal_wall_clock: bool = False) -> str:
    """Writes a study's OUT/table.md (the header line, each arm's final test medians with the bootstrap
    interval of their mean, the final means over `wide` = (episodes, {arm: each seed's scores}) held-out
    episodes when given, then the test median at each test point) and OUT/curves.png; returns the table."""
    lines = [header, "", "| arm | final test median per seed | mean | bootstrap 95 % CI of the mean |",
             "|---|---|---|---|", table_row("untrained", baseline)]
    lines += [table_row(f"{arm} ({seeds[0][-1]['episodes']} episodes)", [final_test(r) for r in seeds])
              for arm, seeds in runs.items()]
    if wide is not None:
        lines += ["", *held_out_lines(*wide, "The final mean of each run")]
    lines += ["", "Test median of the mean at each test point, per seed:", "", *progress_table(runs)]
    if equal_wall_clock:
        lines += ["", *equal_wall_clock_lines(runs)]
    table = "\n".join(lines)
    (out / "table.md").write_text(table + "\n")
    plot(runs, out / "curves.png", title)
    return table


def held_out_lines(episodes: int, scores: dict[str, list[list[float]]], what: str) -> list[str]:
    """The held-out table: per arm ({arm: each seed's scores}) the median per seed, their median over seeds
    with its interval over seeds (their range: for 3 seeds the range holds the median of the seeds'
    distribution with probability 1 - 2/2^3 = 75 %), the bootstrap 95 % interval of their mean over seeds;
    then all its episodes pooled, their median with quartiles and a bootstrap 95 % interval of that median
    (resampling episodes); `what` names the policies scored."""
    lines = [f"{what} on {episodes} held-out test episodes of its run seed: the median "
             f"per seed; their median over seeds with the seeds' range; the bootstrap 95 % interval of their "
             f"mean over seeds; then all the arm's episodes pooled, their median with quartiles, and a "
             f"bootstrap 95 % interval of that median (resampling episodes):", "",
             "| arm | median per seed | median over seeds (range) | mean | bootstrap 95 % CI of the mean "
             "| pooled median (quartiles) | bootstrap 95 % CI of the pooled median |", "|---|---|---|---|---|---|---|"]
    for arm, per_seed in scores.items():
        medians = [float(np.median(v)) for v in per_seed]
        pooled = np.concatenate(per_seed)
        q25, q50, q75 = np.percentile(pooled, [25, 50, 75])
        low, high = bootstrap_ci(pooled, np.median)
        mean_low, mean_high = bootstrap_ci(medians)
        lines.append(f"| {arm} | {', '.join(f'{v:.2f}' for v in medians)} | {np.median(medians):.2f} "
                     f"({min(medians):.2f} to {max(medians):.2f}) | {np.mean(medians):.2f} | {mean_low:.2f} to "
                     f"{mean_high:.2f} | {q50:.2f} ({q25:.2f} to {q75:.2f}) | {low:.2f} to {high:.2f} |")
    return lines


def plot(runs: dict[str, list[list[dict]]], out: Path, title: str) -> Path:
    """Fig. 4 layout; each arm's line is the median over its seeds, the band the median of their quartiles."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharey="row", constrained_layout=True)
    for k, (arm, seeds) in enumerate(runs.items()):
        variant, style = next((v for suffix, v in VARIANTS.items() if suffix in arm), (None, "-"))
        # Line and band alike; an arm of no algorithm by order.
        colour = variant or COLOURS.get(arm.split("-")[0], f"C{k}")
        n = min(len(rows) for rows in seeds)
        for col, xkey in enumerate(("iteration", "episodes")):
            x = [seeds[0][i][xkey] for i in range(n)]
            med = np.median([[rows[i]["train_median"] for i in range(n)] for rows in seeds], axis=0)
            q25 = np.median([[rows[i]["train_q25"] for i in range(n)] for rows in seeds], axis=0)
            q75 = np.median([[rows[i]["train_q75"] for i in range(n)] for rows in seeds], axis=0)
            axes[0, col].plot(x, med, style, color=colour, label=arm)
            axes[0, col].fill_between(x, q25, q75, color=colour, alpha=0.2, linewidth=0)
            tested = [i for i in range(n) if seeds[0][i]["test_median"] is not None]
            tx = [seeds[0][i][xkey] for i in tested]
            tests = np.array([[rows[i]["test_median"] for i in tested] for rows in seeds])
            axes[1, col].plot(tx, np.median(tests, axis=0), style, marker="o", ms=3, color=colour, label=arm)
            if len(seeds) > 1:
                axes[1, col].fill_between(tx, tests.min(axis=0), tests.max(axis=0), color=colour, alpha=0.15,
                                          linewidth=0)
    for col, xlabel in enumerate(("iteration", "episodes")):
        axes[0, col].set(title="perturbed members (median, 25-75 %)", xlabel=xlabel, ylabel="score")
        axes[1, col].set(title="test score of the mean (median over seeds, band: range)", xlabel=xlabel,
                         ylabel="score")
    for ax in axes.flat:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def main() -> int:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=sorted(STUDIES))
    parser.add_argument("--population", type=int, help="N (default: the study's, 300)")
    parser.add_argument("--iterations", type=int, help="iterations per run (default: the study's)")
    parser.add_argument("--seeds", type=int, help="run seeds per arm (default: the study's)")
    parser.add_argument("--test-every", type=int, help="test the mean every K iterations (default: the study's)")
    parser.add_argument("--test-episodes", type=int, default=10)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--out", default="runs/learning")
    parser.add_argument("--arms", nargs="+", choices=sorted({arm.name for st in STUDIES.values() for arm in st["arms"]}),
                        help="only these arms of the study")
    parser.add_argument("--step", type=int, help="advance all runs together, K iterations at a time")
    parser.add_argument("--final-episodes", type=int, default=100,
                        help="held-out episodes per run seed for the final means' table (0: none)")
    args = parser.parse_args()
    study = STUDIES[args.study]
    if args.final_episodes < 0:
        parser.error(f"--final-episodes must be at least 0, got {args.final_episodes}")
    if args.step is not None and args.step < 1:
        parser.error(f"--step must be at least 1, got {args.step}")
    missing = set(args.arms or ()) - {arm.name for arm in study["arms"]}
    if missing:
        parser.error(f"the {args.study} study has no arm {', '.join(sorted(missing))}")
    population = args.population or study["population"]
    iterations = args.iterations or study["iterations"]
    n_seeds = args.seeds or study["seeds"]
    out = Path(args.out) / args.study
    mission = study["mission"]
    arms = [arm for arm in study["arms"] if not args.arms or arm.name in args.arms]
    runs: dict[str, list[list[dict]]] = {}
    # With --step K every run goes to K iterations, then all to 2K, ...: a study cut short leaves its arms
    # at the same progress rather than some finished and others not started.
    targets = sorted({*range(args.step, iterations, args.step), iterations}) if args.step else [iterations]
    for target in targets:
        runs = {}
        for arm in arms:
            for seed in range(n_seeds):
                # Equal episodes per iteration: m episodes per sample for N/m samples (kept even for mirroring).
                n = population if arm.m == 1 else max(2, 2 * round(population / arm.m / 2))
                folder = out / f"{arm.name}-seed{seed}"
                rows = train(mission, folder, arm.algo, seed, n, target, arm.m,
                             args.test_every or study["test_every"], args.test_episodes, args.workers,
                             options=dict(arm.options), overrides=arm.overrides, **dict(arm.settings))
                runs.setdefault(arm.name, []).append(rows)
                print(f"{arm.name} seed {seed}: {rows[-1]['iteration']} iterations, {rows[-1]['episodes']} "
                      f"episodes, final test median {final_test(rows):.2f}", flush=True)
    baseline = [untrained(mission, s, args.test_episodes, args.workers) for s in range(n_seeds)]
    header = (f"{mission}: N {population}, {iterations} iterations, {n_seeds} run seed(s) per arm, "
              f"{args.test_episodes} held-out test episodes per seed; settings: {', '.join(map(describe, arms))}")
    wide = (wide_evaluation(out, mission, runs, n_seeds, args.final_episodes, args.workers, iterations)
            if args.final_episodes else None)
    print(write_results(out, header, baseline, runs, f"{Path(mission).stem}: N {population}, {n_seeds} seed(s) per arm",
                        wide, study.get("equal_wall_clock", False)))
    return 0


def run_study(main) -> None:
    """Runs a study script's main. A study runs for hours: Ctrl-C or SIGTERM stops it cleanly (the pool shut
    down, "interrupted", exit 130) and the same command continues it from the checkpoints it left."""
    sys.exit(guarded(main))


if __name__ == "__main__":
    run_study(main)
