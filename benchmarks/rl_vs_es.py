"""ES against MAPPO at an equal budget (issue #28 §3): the same wall-clock on the same cores per run.

    .venv/bin/python benchmarks/rl_vs_es.py [--minutes 30] [--arms mappo es] [--seeds 0 1 2] [--out runs/rl_vs_es]

On missions/base_attack_small.xml, blue trained, red's defenders as the mission flies them. Each run trains
for --minutes of wall-clock on --cores cores (2), counted over its training alone: the test points and
the set-up (the pool's start, the env's compile) are outside it, the same for both arms.

- `es`: the project's trainer (swarm_evolve.train's Trainer, as benchmarks/learning.py trains), N 300, m 1,
  --es-sigma and --es-lr (default: ES's defaults), on --cores worker processes. It stops after the
  iteration in which the budget ran out, so its es-train/config.json's `iterations` is a cap never
  reached (TrainConfig's `deadline` is another thing: how long a Ray iteration waits for stragglers).
- `mappo`: MAPPO from TorchRL's pieces (benchmarks/mappo.py, which gives the hyper-parameters and their
  sources), collecting from the env's vector form in this process, torch on --cores threads. It stops
  after the update in which the budget ran out.

Both start from the same policy (the network's seeded initialisation), and both are scored by the engine
on the same episodes: MAPPO's deterministic action, tanh of its actor's mean, is the engine's own network,
exported into a policy file (tests/benchmarks/test_rl_vs_es.py checks that the two give the same actions
and scores). Every --test-minutes of training (and before and after it) the current policy plays the
first --test-episodes (10) test episodes of its run seed; at the end the final policy plays the first
--final-episodes (100), the stream learning.py's tables use.

Writes per run OUT/ARM-seedS/config.json (what was run), metrics.csv (a row per iteration or update: the
training's wall-clock and CPU seconds, its episodes and agent-steps, test scores where tested, and the
arm's own columns) and policy.npz (the final policy, engine format; ES's trainer folder es-train/ beside
it without its checkpoint); for the study OUT/table.md and OUT/curves.png. A run folder holding its
policy.npz is only re-tabulated; one without (an interrupted run) is run again from scratch. --arms and
--seeds choose the runs, so a study can be spread over sittings.

`train_median` is ES's population median of the iteration, and MAPPO's median score of the training
episodes (sampled actions) that ended since the row before. Agent-steps count the controlled agents (10) at every engine step of every episode flown, dead ones
included, the same for both arms; MAPPO's `samples` are the live agents' steps it trains on. A route's
cost per step is its agent-steps per CPU second of the work that flies them: MAPPO's collection (the env,
the actor's forward pass and TorchRL's collector), ES's episode workers.
"""

from __future__ import annotations

import csv
import json
import multiprocessing
import os
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from learning import held_out_lines, run_study, test_scores, untrained_scores
from swarm_evolve import build_info
from swarm_evolve import policy as policy_files
from swarm_evolve.cli.common import Parser, UserError
from swarm_evolve.evaluate import EpisodeJob, ExplicitMember, LocalPool, test_seeds
from swarm_evolve.evaluate.context import rollout
from swarm_evolve.layout import policy_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.mission.dump import content_hash
from swarm_evolve.optim import OPTIMIZERS
from swarm_evolve.sim import Simulator
from swarm_evolve.train import TrainConfig, Trainer
from swarm_evolve.train import run_folder as rf

# torch's OpenMP threads sleep while they wait instead of spinning (read when torch loads, so before any
# import of it; the collectors' processes inherit it). Spinning costs MAPPO's update its budget wherever
# anything else runs: on two loaded cores an update on 2 threads took 13 CPU s and 40 s spinning, 3.3 CPU
# s and 10 s passive (the same work as on one thread). The engine uses no OpenMP.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

MISSION = "missions/base_attack_small.xml"
TEAM = "blue"
ARMS = ("mappo", "es")
COLOURS = {"mappo": "tab:red", "es": "tab:blue"}
COMMON = ("wall_s", "cpu_s", "episodes", "agent_steps", "train_median", "test_median", "test_q25", "test_q75")
ES_COLUMNS = COMMON + ("iteration", "eval_cpu_s")
MAPPO_COLUMNS = COMMON + ("update", "samples", "collect_s", "collect_cpu_s", "update_s", "loss_objective",
                          "loss_critic", "loss_entropy", "action_std")
POLICY = "policy.npz"
ES_FOLDER = "es-train"


class BudgetSpent(Exception):
    """Raised after the log point at which a run's training time reached its budget."""


# -- clocks -----------------------------------------------------------------------------------------------

def _stat_fields(pid: int | str) -> list[str] | None:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()
    except OSError:  # the process ended meanwhile
        return None


def descendants_cpu_seconds() -> float:
    """CPU seconds of this process's live descendants (a pool's workers), from /proc."""
    children: dict[int, list[int]] = {}
    for name in os.listdir("/proc"):
        fields = _stat_fields(name) if name.isdigit() else None
        if fields:
            children.setdefault(int(fields[1]), []).append(int(name))
    total, todo = 0.0, [os.getpid()]
    while todo:
        for child in children.get(todo.pop(), []):
            fields = _stat_fields(child)
            if fields:
                total += (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
            todo.append(child)
    return total


class TrainingClock:
    """Wall-clock and CPU seconds (this process's threads and its workers') of the training alone:
    `start()` and `stop()` around each piece of training, so that tests and set-up count for nothing."""

    def __init__(self, budget_s: float):
        self.budget_s, self.wall_s, self.cpu_s, self.workers_cpu_s = budget_s, 0.0, 0.0, 0.0
        self._mark = None

    def start(self) -> None:
        workers = descendants_cpu_seconds()
        self._mark = (time.perf_counter(), time.process_time() + workers, workers)

    def stop(self) -> None:
        workers = descendants_cpu_seconds()
        wall, cpu, workers_before = self._mark
        self.wall_s += time.perf_counter() - wall
        self.cpu_s += time.process_time() + workers - cpu
        self.workers_cpu_s += workers - workers_before

    @property
    def spent(self) -> bool:
        return self.wall_s >= self.budget_s


class TestSchedule:
    """When a run's current policy is tested: before training, every `every_s` of training, at the end."""

    def __init__(self, every_s: float):
        self.every_s, self.next_s = every_s, 0.0

    def due(self, clock: TrainingClock) -> bool:
        if clock.spent or clock.wall_s >= self.next_s:
            self.next_s = (clock.wall_s // self.every_s + 1) * self.every_s
            return True
        return False


def test_columns(scores) -> dict:
    if scores is None:
        return {"test_median": None, "test_q25": None, "test_q75": None}
    q25, q50, q75 = np.percentile(np.asarray(scores, dtype=np.float64), [25, 50, 75])
    return {"test_median": float(q50), "test_q25": float(q25), "test_q75": float(q75)}


class MetricsCsv:
    """A run's metrics.csv, a row per log point, flushed as written."""

    def __init__(self, path: Path, columns: tuple[str, ...]):
        self.columns = columns
        self._file = open(path, "w", newline="")
        self._writer = csv.DictWriter(self._file, columns)
        self._writer.writeheader()

    def write(self, row: dict) -> None:
        self._writer.writerow({k: "" if row.get(k) is None else row[k] for k in self.columns})
        self._file.flush()

    def close(self) -> None:
        self._file.close()


def read_rows(folder: Path) -> list[dict]:
    with open(folder / "metrics.csv", newline="") as f:
        return [{k: None if v == "" else float(v) for k, v in row.items()} for row in csv.DictReader(f)]


# -- ES -----------------------------------------------------------------------------------------------------

class CountingRollout:
    """The pool's runner: the engine's batched rollout (swarm_evolve.evaluate.context.rollout), adding each
    episode's engine steps to a counter shared with the workers, for the agent-steps ES flew."""

    def __init__(self):
        self.steps = multiprocessing.get_context("spawn").Value("q", 0)

    def __call__(self, sim, members, seeds, gains):
        results = rollout(sim, members, seeds, gains)
        with self.steps.get_lock():
            self.steps.value += sum(result.steps for result in results)
        return results


class BudgetTrainer(Trainer):
    """The project's trainer, its iterations timed by a TrainingClock, tested on a TestSchedule and logged to
    the study's metrics; it stops (BudgetSpent) after the iteration in which the budget ran out."""

    def __init__(self, config: TrainConfig, clock: TrainingClock, schedule: TestSchedule, metrics: MetricsCsv,
                 agents: int):
        self.counter = CountingRollout()
        super().__init__(config, resume=False, progress=False, runner=self.counter)
        self.clock, self.schedule, self.study_metrics, self.agents = clock, schedule, metrics, agents
        self.test_steps = 0  # the counter's engine steps of test episodes, which are not training

    def _iteration(self, pool):
        if self.iteration == 0:
            self._log(pool, None)
        self.clock.start()
        row = super()._iteration(pool)[self.target.team]
        self.clock.stop()
        self._log(pool, row)
        if self.clock.spent:
            raise BudgetSpent
        return {self.target.team: row}

    def _log(self, pool, row: dict | None) -> None:
        tests = None
        if self.schedule.due(self.clock):
            before = self.counter.steps.value
            tests = self._test(pool).scores[self.target.team]
            self.test_steps += self.counter.steps.value - before
        self.study_metrics.write({
            "wall_s": self.clock.wall_s, "cpu_s": self.clock.cpu_s, "episodes": self.episodes,
            "agent_steps": self.agents * (self.counter.steps.value - self.test_steps),
            "train_median": None if row is None else row["train_median"], **test_columns(tests),
            "iteration": self.iteration, "eval_cpu_s": self.clock.workers_cpu_s})


def train_es(folder: Path, mission: str, seed: int, budget_s: float, cores: int, test_every_s: float,
             test_episodes: int, population: int, sigma: float, lr: float) -> None:
    clock, schedule = TrainingClock(budget_s), TestSchedule(test_every_s)
    metrics = MetricsCsv(folder / "metrics.csv", ES_COLUMNS)
    config = TrainConfig(mission=mission, out=str(folder / ES_FOLDER), algo="es", iterations=10**9,
                         population=population, sigma=sigma, lr=lr, workers=cores, seed=seed, test_every=0,
                         test_episodes=test_episodes)
    trainer = BudgetTrainer(config, clock, schedule, metrics, len(controlled_rows(trainer_sim(mission))))
    try:
        trainer.run()
    except BudgetSpent:
        pass
    finally:
        metrics.close()
    train_folder = folder / ES_FOLDER
    for name in (rf.CHECKPOINT, rf.METRICS_JSONL, rf.BEST):  # the training state is not kept
        (train_folder / name).unlink(missing_ok=True)
    (train_folder / rf.LATEST).replace(folder / POLICY)


def trainer_sim(mission: str) -> Simulator:
    return Simulator(load_mission(mission))


def controlled_rows(sim: Simulator) -> list[int]:
    team = list(sim.model.team_names).index(TEAM)
    return [row for row, t in enumerate(sim.model.agent_team) if t == team]


# -- MAPPO --------------------------------------------------------------------------------------------------

def train_mappo(folder: Path, mission: str, seed: int, budget_s: float, cores: int, test_every_s: float,
                test_episodes: int, settings, overrides=()) -> None:
    """One MAPPO run to the budget, tested through the engine on the exported policy."""
    import torch

    from mappo import Mappo

    torch.set_num_threads(cores)
    sim = trainer_sim(mission)
    (name, info), = list(sim.policies.items())[:1]
    layout = policy_layout(sim, name)
    run = Mappo(mission, tuple(info.layers), layout.initial().astype(np.float32), settings, seed, overrides,
                collectors=cores)
    clock, schedule = TrainingClock(budget_s), TestSchedule(test_every_s)
    metrics = MetricsCsv(folder / "metrics.csv", MAPPO_COLUMNS)
    seeds = tuple(test_seeds(seed, test_episodes))
    collect_s = collect_cpu_s = update_s = 0.0
    terms: dict = {}
    try:
        with LocalPool({TEAM: layout}, cores) as pool:
            def log(train_scores):
                tests = engine_scores(pool, layout, run.policy(), seeds) if schedule.due(clock) else None
                flown = run.flown
                metrics.write({"wall_s": clock.wall_s, "cpu_s": clock.cpu_s, "episodes": flown.episodes,
                               "agent_steps": run.n_agents * flown.engine_steps,
                               "train_median": float(np.median(train_scores)) if train_scores else None,
                               **test_columns(tests), "update": run.updates, "samples": flown.samples,
                               "collect_s": collect_s, "collect_cpu_s": collect_cpu_s, "update_s": update_s,
                               **terms})

            log(None)
            while not clock.spent:
                clock.start()
                wall, cpu = time.perf_counter(), time.process_time() + descendants_cpu_seconds()
                batch = run.collect()
                collect_s += time.perf_counter() - wall
                collect_cpu_s += time.process_time() + descendants_cpu_seconds() - cpu
                wall = time.perf_counter()
                terms = run.update(batch)
                update_s += time.perf_counter() - wall
                clock.stop()
                log(run.flown.take_scores())
    finally:
        metrics.close()
        run.close()
    policy_files.save(folder / POLICY, run.policy(), layers=info.layers, activation=info.activation,
                      metadata={"mission": sim.mission.name, "mission_sha256": content_hash(sim.mission),
                                "algo": "mappo", "team": TEAM, "settings": settings.to_dict(), "seed": seed,
                                "updates": run.updates, "episodes": run.flown.episodes, "commit": build_info.COMMIT})


def engine_scores(pool: LocalPool, layout, vector, seeds) -> list[float]:
    """Blue's scores with `vector` (the policy's whole layout) on `seeds`, by the engine (the pool), as ES's
    test points and learning.py's held-out evaluation score."""
    job = EpisodeJob(0, TEAM, ExplicitMember(np.asarray(vector, dtype=np.float64)), tuple(seeds))
    return [float(x) for x in pool.evaluate([job])[0].scores[TEAM]]


# -- the study ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Study:
    minutes: float
    cores: int
    test_minutes: float
    test_episodes: int
    population: int
    es_sigma: float
    es_lr: float

    def run_config(self, arm: str, seed: int, mappo_settings: dict | None) -> dict:
        """What a run folder's config.json records; a kept run is re-tabulated only where it matches."""
        config = {"arm": arm, "seed": seed, "mission": MISSION, "team": TEAM, "minutes": self.minutes,
                  "cores": self.cores, "test_minutes": self.test_minutes, "test_episodes": self.test_episodes}
        if arm == "es":
            config["settings"] = {"population": self.population, "sigma": self.es_sigma, "lr": self.es_lr,
                                  "episodes_per_sample": 1}
        else:
            config["settings"] = mappo_settings
        return config


def run_once(out: Path, study: Study, arm: str, seed: int, mappo_settings: dict | None) -> Path:
    """The run's folder, trained unless it holds the finished run of these settings."""
    folder = out / f"{arm}-seed{seed}"
    config = study.run_config(arm, seed, mappo_settings)
    stored = folder / "config.json"
    if (folder / POLICY).exists():
        kept = json.loads(stored.read_text())
        kept = {k: v for k, v in kept.items() if k in config}
        if kept != config:
            differ = ", ".join(k for k in config if kept.get(k) != config[k])
            raise UserError(f"{folder} holds a finished run with other settings ({differ}); use another --out, "
                            f"or remove the folder to run it again")
        return folder
    if folder.exists():  # an unfinished run: whole runs only, so it starts again
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    versions = {"commit": build_info.COMMIT}
    if arm == "mappo":
        import tensordict
        import torch
        import torchrl

        versions |= {"torch": torch.__version__, "torchrl": torchrl.__version__,
                     "tensordict": tensordict.__version__}
    stored.write_text(json.dumps({**config, **versions}, indent=2) + "\n")
    budget_s, test_s = study.minutes * 60.0, study.test_minutes * 60.0
    if arm == "es":
        train_es(folder, MISSION, seed, budget_s, study.cores, test_s, study.test_episodes, study.population,
                 study.es_sigma, study.es_lr)
    else:
        from mappo import MappoSettings

        train_mappo(folder, MISSION, seed, budget_s, study.cores, test_s, study.test_episodes,
                    MappoSettings(**{**mappo_settings, "critic_cells": tuple(mappo_settings["critic_cells"])}))
    return folder


def mappo_settings_of(items: list[str]) -> dict:
    """MAPPO's settings, its defaults but for --mappo KEY=VALUE, as config.json records them."""
    try:
        from mappo import MappoSettings
    except ImportError as error:
        raise UserError(f"the mappo arm needs the rl extra (pip install '.[rl]'): {error}") from None
    try:
        settings = MappoSettings.parse(items)
    except ValueError as error:
        raise UserError(str(error)) from None
    return {**settings.to_dict(), "critic_cells": list(settings.critic_cells)}


def held_out_scores(out: Path, arms, seeds, episodes: int, cores: int) -> dict[str, list[list[float]]]:
    """The untrained network's and every run's final policy's scores on the first `episodes` test seeds of
    each run seed, all by the engine."""
    scores = {"untrained": [untrained_scores(MISSION, s, episodes, cores) for s in seeds]}
    sim = trainer_sim(MISSION)
    (name, _), = list(sim.policies.items())[:1]
    layout = policy_layout(sim, name)
    for arm in arms:
        scores[arm] = [test_scores(TEAM, layout, policy_files.load(out / f"{arm}-seed{s}" / POLICY).params, s,
                                   episodes, cores) for s in seeds]
    return scores


def joined(values, spec: str) -> str:
    return ", ".join(format(v, spec) for v in values)


def step_costs(runs: dict[str, list[list[dict]]]) -> list[str]:
    """Per arm and seed: episodes and agent-steps in the budget, the cores used (CPU over wall), and the
    route's agent-steps per CPU second."""
    lines = ["| arm | episodes per seed | agent-steps per seed | CPU s / wall s | agent-steps per CPU s of the route "
             "| agent-steps per CPU s of the whole training |", "|---|---|---|---|---|---|"]
    for arm, seeds in runs.items():
        last = [rows[-1] for rows in seeds]
        route_cpu = "collect_cpu_s" if arm == "mappo" else "eval_cpu_s"
        route = [r["agent_steps"] / max(r[route_cpu], 1e-9) for r in last]
        whole = [r["agent_steps"] / max(r["cpu_s"], 1e-9) for r in last]
        cores = [r["cpu_s"] / max(r["wall_s"], 1e-9) for r in last]
        lines.append(f"| {arm} | {joined([r['episodes'] for r in last], ',.0f')} "
                     f"| {joined([r['agent_steps'] for r in last], ',.0f')} | {joined(cores, '.2f')} "
                     f"| {joined(route, ',.0f')} | {joined(whole, ',.0f')} |")
    return lines


def tested(rows: list[dict]) -> list[dict]:
    return [r for r in rows if r["test_median"] is not None]


def progress_lines(runs: dict[str, list[list[dict]]]) -> list[str]:
    lines = ["| arm | test point | training minutes per seed | episodes per seed | test median per seed |",
             "|---|---|---|---|---|"]
    for arm, seeds in runs.items():
        points = [tested(rows) for rows in seeds]
        for k in range(min(len(p) for p in points)):
            at = [p[k] for p in points]
            lines.append(f"| {arm} | {k} | {joined([r['wall_s'] / 60 for r in at], '.1f')} "
                         f"| {joined([r['episodes'] for r in at], ',.0f')} "
                         f"| {joined([r['test_median'] for r in at], '.1f')} |")
    return lines


def plot(runs: dict[str, list[list[dict]]], path: Path, title: str) -> None:
    """Test score against training minutes and against episodes: per arm the median over seeds of the k-th
    test point (at the seeds' median x), the band their range."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True, constrained_layout=True)
    for arm, seeds in runs.items():
        points = [tested(rows) for rows in seeds]
        n = min(len(p) for p in points)
        scores = np.array([[p[k]["test_median"] for k in range(n)] for p in points])
        for ax, (key, scale) in zip(axes, (("wall_s", 1 / 60), ("episodes", 1))):
            x = np.median([[p[k][key] * scale for k in range(n)] for p in points], axis=0)
            ax.plot(x, np.median(scores, axis=0), marker="o", ms=3, color=COLOURS.get(arm), label=arm)
            if len(seeds) > 1:
                ax.fill_between(x, scores.min(axis=0), scores.max(axis=0), color=COLOURS.get(arm), alpha=0.15,
                                linewidth=0)
    axes[0].set(xlabel="training wall-clock, minutes", ylabel="test score (median of the test episodes)")
    axes[1].set(xlabel="episodes", xscale="symlog")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_results(out: Path, study: Study, runs, scores, episodes: int, mappo_settings: dict | None) -> str:
    settings = [f"es N {study.population} σ {study.es_sigma:g} lr {study.es_lr:g}"] if "es" in runs else []
    if "mappo" in runs:
        settings.append("mappo " + ", ".join(f"{k} {v}" for k, v in mappo_settings.items()))
    seeds = len(next(iter(runs.values())))
    lines = [f"{MISSION}, {TEAM} trained: {study.minutes:g} minutes of training on {study.cores} cores per run, "
             f"{seeds} run seed(s) per arm; {'; '.join(settings)}", "",
             *held_out_lines(episodes, scores, "The final policy of each run"), "",
             "The budget's work and the cost per step of each route (MAPPO: its collection; ES: its episode "
             "workers):", "", *step_costs(runs), "",
             f"Test points ({study.test_episodes} test episodes each):", "", *progress_lines(runs)]
    table = "\n".join(lines)
    (out / "table.md").write_text(table + "\n")
    plot(runs, out / "curves.png", f"base_attack_small: ES against MAPPO, {study.minutes:g} min on "
                                   f"{study.cores} cores per run")
    return table


def main() -> int:
    parser = Parser(description=__doc__.splitlines()[0])
    parser.add_argument("--arms", nargs="+", choices=ARMS, default=list(ARMS))
    parser.add_argument("--seeds", nargs="+", type=int, default=[0, 1, 2], help="run seeds (default: 0 1 2)")
    parser.add_argument("--minutes", type=float, default=30.0, help="training wall-clock per run (default 30)")
    parser.add_argument("--cores", type=int, default=2, help="ES workers, MAPPO's torch threads (default 2)")
    parser.add_argument("--test-minutes", type=float, default=3.0, help="test the policy every M training minutes")
    parser.add_argument("--test-episodes", type=int, default=10)
    parser.add_argument("--final-episodes", type=int, default=100, help="held-out episodes per run seed")
    parser.add_argument("--population", type=int, default=300, help="ES's N (default 300)")
    defaults = OPTIMIZERS["es"].DEFAULTS
    parser.add_argument("--es-sigma", type=float, default=defaults["sigma"], help=f"default {defaults['sigma']:g}")
    parser.add_argument("--es-lr", type=float, default=defaults["lr"], help=f"ES's Adam step (default {defaults['lr']:g})")
    parser.add_argument("--mappo", nargs="+", default=[], metavar="KEY=VALUE",
                        help="MAPPO settings other than benchmarks/mappo.py's MappoSettings defaults, e.g. epochs=10")
    parser.add_argument("--out", default="runs/rl_vs_es")
    args = parser.parse_args()
    for key in ("minutes", "test_minutes", "es_sigma", "es_lr"):
        if not getattr(args, key) > 0:
            parser.error(f"--{key.replace('_', '-')} must be greater than 0, got {getattr(args, key)}")
    for key in ("cores", "test_episodes", "final_episodes", "population"):
        if getattr(args, key) < 1:
            parser.error(f"--{key.replace('_', '-')} must be at least 1, got {getattr(args, key)}")
    if min(args.seeds) < 0 or len(set(args.seeds)) != len(args.seeds):
        parser.error(f"--seeds must be distinct non-negative integers, got {args.seeds}")
    study = Study(args.minutes, args.cores, args.test_minutes, args.test_episodes, args.population, args.es_sigma,
                  args.es_lr)
    out = Path(args.out)
    arms = [arm for arm in ARMS if arm in args.arms]
    if args.mappo and "mappo" not in arms:
        parser.error("--mappo sets the mappo arm, which --arms leaves out")
    mappo_settings = mappo_settings_of(args.mappo) if "mappo" in arms else None
    if mappo_settings and mappo_settings["n_envs"] % args.cores:
        parser.error(f"MAPPO's n_envs {mappo_settings['n_envs']} must divide among the --cores {args.cores} collectors")
    runs = {}
    for arm in arms:
        for seed in args.seeds:
            rows = read_rows(run_once(out, study, arm, seed, mappo_settings))
            runs.setdefault(arm, []).append(rows)
            final = tested(rows)[-1]
            print(f"{arm} seed {seed}: {final['wall_s'] / 60:.1f} min, {final['episodes']:,.0f} episodes, "
                  f"final test median {final['test_median']:.2f}", flush=True)
    scores = held_out_scores(out, arms, args.seeds, args.final_episodes, args.cores)
    print(write_results(out, study, runs, scores, args.final_episodes, mappo_settings))
    return 0


if __name__ == "__main__":
    run_study(main)
