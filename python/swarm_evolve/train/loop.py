"""The training loop (paper Alg. 1 and 2 around the simulator) over one or more *sides*: each iteration every
side's optimizer asks for a population, a pairing turns the populations into episode jobs (solo: each
sample against the mission's own opponents; co-evolution, train/coevolve.py: paired with the other team),
the evaluator runs them, every side is told its own scores, the means are tested, and each side writes its
metrics row and policy files before one checkpoint covers them all. A run is a pure function of its
config: resuming from a checkpoint continues bit for bit."""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np

from swarm_evolve import build_info
from swarm_evolve.evaluate import (EpisodeJob, Evaluator, ExplicitMember, Opponent, episode_seeds, noise_seed_sequence,
                                   open_evaluator, population_distribution, population_jobs, test_seeds)
from swarm_evolve.layout import Layout
from swarm_evolve.mission import load_mission
from swarm_evolve.mission.dump import content_hash, dump_yaml
from swarm_evolve.optim import OPTIMIZERS
from swarm_evolve.optim.base import option_names
from swarm_evolve.optim.behaviour import (BEHAVIOURS, DEFAULT_BEHAVIOUR, FRAMED, BaseFrame, base_frame,
                                         behaviour_matrix)
from swarm_evolve.sim import PolicyInfo, Simulator
from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.blocks import make_run_optimizer
from swarm_evolve.train.config import TrainConfig, TrainError, check
from swarm_evolve.train.folder_check import prepare_folder, stored_config
from swarm_evolve.train.mission_settings import mission_behaviour, record_mission_settings
from swarm_evolve.train.progress import Progress
from swarm_evolve.train.sides import RULES, Side, block_columns, initial_vector
from swarm_evolve.train.skipped import told_fitness
from swarm_evolve.train.target import choose_target

__all__ = ["COLUMNS", "TIMING_COLUMNS", "Games", "Pairing", "Solo", "TrainError", "Trainer", "Training",
           "choose_target", "score_stats"]

SCORE_STATS = ("median", "mean", "q25", "q75", "min", "max")
COLUMNS = (["iteration", "episodes", "wall_time"] + [f"train_{s}" for s in SCORE_STATS]
           + [f"test_{s}" for s in SCORE_STATS]
           + ["param_norm", "update_norm", "sigma_mean", "sigma_min", "sigma_max", "episodes_per_s",
              "episode_time", "update_time", "skipped"])
# Columns that measure the machine rather than the run; everything else repeats bit for bit.
TIMING_COLUMNS = ("wall_time", "episodes_per_s", "episode_time", "update_time")


def score_stats(prefix: str, scores) -> dict:
    if scores is None:
        return {f"{prefix}_{s}": None for s in SCORE_STATS}
    scores = np.asarray(scores, dtype=np.float64)
    q25, median, q75 = np.percentile(scores, [25, 50, 75])
    return {f"{prefix}_median": float(median), f"{prefix}_mean": float(scores.mean()), f"{prefix}_q25": float(q25), f"{prefix}_q75": float(q75),
            f"{prefix}_min": float(scores.min()), f"{prefix}_max": float(scores.max())}


@dataclass
class Games:
    """An iteration's episode jobs, and per side the job that scores each of its samples."""

    jobs: list[EpisodeJob]
    scored_by: dict[str, list[int]]


class Pairing(Protocol):
    """Who plays whom: what the loop asks of `Solo` and `train.coevolve.Paired`."""

    def games(self, k: int, populations: dict) -> Games:
        """Iteration k's jobs for the sides' populations ({side: population})."""

    def told(self, games: Games, results: list) -> None:
        """After every side was told its scores (results: one per job, None where a deadline skipped it)."""

    def row(self, team: str, games: Games, results: list, tests) -> dict:
        """The pairing's columns of a side's metrics row (tests: the test job's result, or None)."""

    def after(self, iteration: int, sides: list[Side]) -> None:
        """At the end of an iteration, before the rows: e.g. the opponent pools take their snapshots."""

    def metadata(self, team: str) -> dict:
        """What a side's policy files say of the pairing."""

    def state(self) -> dict:
        """Its checkpoint arrays."""

    def load(self, state: dict, iteration: int) -> None:
        """Restores what state() saved, from a checkpoint at `iteration`."""


class Solo:
    """The pairing of a run with one side: sample i plays the mission's own opponents on the episode seeds
    of (iteration, i). A deadline (Ray) may skip samples; the fraction skipped is logged and checkpointed."""

    def __init__(self, seed: int, episodes_per_sample: int):
        self.seed, self.m = seed, episodes_per_sample
        self.skipped: list[float] = []  # per iteration, the fraction of its episodes a deadline skipped

    def games(self, k: int, populations: dict) -> Games:
        (team, population), = populations.items()
        seeds = [episode_seeds(self.seed, k, i, self.m) for i in range(len(population))]
        return Games(population_jobs(population, seeds, team), {team: list(range(len(population)))})

    def told(self, games: Games, results: list) -> None:
        self.skipped.append(1.0 - sum(r is not None for r in results) / len(results))

    def row(self, team: str, games: Games, results: list, tests) -> dict:
        return {"skipped": self.skipped[-1]}

    def after(self, iteration: int, sides: list[Side]) -> None:
        pass

    def metadata(self, team: str) -> dict:
        return {}

    def state(self) -> dict:
        return {"skipped": np.asarray(self.skipped, dtype=np.float64)}

    def load(self, state: dict, iteration: int) -> None:
        # Checkpoints from before the deadline existed skipped nothing.
        self.skipped = [float(f) for f in state.get("skipped", np.zeros(iteration))]


class Training:
    """The one loop over sides. A subclass chooses the sides and their pairing (`Trainer`: one side, solo;
    `train.coevolve.Coevolver`: one side per team, paired) and sets `sides` and `pairing`."""

    def __init__(self, config, train: TrainConfig, resume: bool, progress: bool, runner, tensorboard: bool):
        self.config, self.train = config, train  # config: what config.json records (TrainConfig or more)
        self.folder = Path(train.out)
        self.mission = load_mission(train.mission, list(train.overrides))
        self.sim = Simulator(self.mission)
        self.resume, self.show_progress, self.runner, self.tensorboard = resume, progress, runner, tensorboard
        self.iteration, self.episodes, self.wall_time = 0, 0, 0.0
        # The commit the installed package was built from, not the checkout the trainer runs in, which may
        # be the user's own project or none.
        self.commit = build_info.COMMIT
        self.sides: list[Side] = []
        self.pairing: Pairing | None = None

    def _check_folder(self) -> None:
        prepare_folder(self.folder, self.config, self.resume, self.mission)

    def _side(self, team: str, layout: Layout, network: PolicyInfo | None, folder: Path, prefix: str, noise,
              init: str, mission_blocks, settings: TrainConfig, extra_columns: list[str]) -> Side:
        x0 = initial_vector(self.sim, layout, network, init)
        settings = self._mission_behaviour(settings)
        optimizer = make_run_optimizer(layout, x0, mission_blocks, settings)
        frame = self._behaviour_frame(getattr(optimizer, "behaviour", None), team, settings)
        blocks = block_columns(layout)
        for name in (rf.METRICS_JSONL, rf.METRICS_CSV):
            rf.inside(self.folder, folder / name)
        metrics = rf.MetricsLog(folder, COLUMNS + extra_columns + blocks)
        slices = dict(layout.slices()) if blocks else {}
        return Side(team, layout, network, folder, prefix, noise, optimizer, metrics, block_slices=slices,
                    behaviour_frame=frame)

    def _mission_behaviour(self, settings: TrainConfig) -> TrainConfig:
        """The settings with the mission's optimize.behaviour as the algorithm's `behaviour` option, where the
        algorithm takes one and --option gave none (--option overrides the mission)."""
        named = mission_behaviour(self.mission)
        cls = OPTIMIZERS.get(settings.algo)
        if not named or cls is None or "behaviour" not in option_names(cls) or "behaviour" in settings.options:
            return settings
        return dataclasses.replace(settings, options={**settings.options, "behaviour": named})

    def _behaviour_frame(self, behaviour: str | None, team: str, settings: TrainConfig) -> BaseFrame | None:
        """The base frame a positional BC is measured in; TrainError where the mission has none for `team`."""
        if behaviour not in FRAMED:
            return None
        try:
            return base_frame(self.mission, team)
        except ValueError as error:
            named = mission_behaviour(self.mission)
            chosen = f" ({settings.algo}'s default)" if behaviour == DEFAULT_BEHAVIOUR and not named else ""
            raise TrainError(f"{self.mission.source}: {error}, so {settings.algo} cannot use behaviour "
                             f"'{behaviour}'{chosen}; choose another with --option behaviour=outcome or the "
                             "mission's optimize.behaviour") from None

    # -- state ----------------------------------------------------------------------------------------
    def _save_state(self) -> None:
        arrays = {}
        for side in self.sides:
            try:
                arrays.update({f"{side.prefix}opt/{k}": np.asarray(v) for k, v in side.optimizer.state_dict().items()})
            except NotImplementedError:  # sep-CMA: pycma's state is not arrays; the run cannot be resumed
                pass
            arrays[f"{side.prefix}best_score"] = np.float64(side.best_score)
        arrays.update(self.pairing.state())
        # The RNG state of a run is its seed and iteration counter: every noise and episode seed is drawn
        # from SeedSequence(run seed, purpose, iteration, sample), so nothing else needs saving.
        arrays.update(run_seed=np.uint64(self.train.seed), iteration=np.int64(self.iteration),
                      episodes=np.int64(self.episodes), wall_time=np.float64(self.wall_time))
        rf.save_checkpoint(self.folder, arrays)

    def _load_state(self) -> None:
        state = rf.load_checkpoint(self.folder)
        if int(state["run_seed"]) != self.train.seed:
            raise TrainError(f"{self.folder}: checkpoint has run seed {int(state['run_seed'])}, config {self.train.seed}")
        for side in self.sides:
            prefix = f"{side.prefix}opt/"
            if not any(key.startswith(prefix) for key in state):
                raise TrainError(f"{self.folder}: the {self.train.algo} optimizer's state cannot be checkpointed, "
                                 f"so this run cannot be resumed")
            side.optimizer.load_state_dict({k[len(prefix):]: v for k, v in state.items() if k.startswith(prefix)})
            self._check_archive(side)
            side.best_score = float(state[f"{side.prefix}best_score"])
        self.iteration = int(state["iteration"])
        self.episodes = int(state["episodes"])
        self.wall_time = float(state["wall_time"])
        self.pairing.load(state, self.iteration)
        for side in self.sides:
            side.restore(side.metrics.truncate_after(self.iteration))

    def _check_archive(self, side: Side) -> None:
        """A novelty run's archive must hold BCs of the kind it measures now: a run started when `outcome` was
        the default holds 3-entry BCs, and `position`'s have 5."""
        behaviour = getattr(side.optimizer, "behaviour", None)
        archive = side.optimizer.state_dict().get("archive") if behaviour is not None else None
        if archive is not None and np.size(archive) and np.shape(archive)[1] != len(BEHAVIOURS[behaviour]):
            raise TrainError(f"{self.folder}: the checkpoint's archive holds behaviour characterisations of "
                             f"{np.shape(archive)[1]} entries, but behaviour '{behaviour}' has "
                             f"{len(BEHAVIOURS[behaviour])}: the run was started with another BC (before 'position' "
                             "was the default, 'outcome' with 3), so it cannot be resumed on this version")

    def _metadata(self, side: Side, iteration: int) -> dict:
        """How the policy was trained: what swarm_evolve.sim checks (the mission hash) and what a reader needs."""
        c = self.train
        settings = {"population": c.population, "sigma": c.sigma, "lr": c.lr, "seed": c.seed,
                    "episodes_per_sample": c.episodes_per_sample, "options": c.options}
        if c.blocks:
            settings["blocks"] = c.blocks
        return {"mission": self.mission.name, "mission_sha256": content_hash(self.mission), "algo": c.algo,
                "team": side.team, "settings": settings, "iterations": iteration, "episodes": self.episodes,
                "commit": self.commit, **self.pairing.metadata(side.team)}

    def _save_policy(self, side: Side, name: str, extra: dict | None = None) -> None:
        rf.inside(self.folder, side.folder / name)
        side.save(name, {**self._metadata(side, self.iteration), **(extra or {})})

    # -- the loop -------------------------------------------------------------------------------------
    def run_sides(self) -> dict[str, list[dict]]:
        """Trains up to the config's iterations in total; returns each side's metrics rows from this call.
        The run holds its folder's lock throughout: a second run on the folder is refused, naming this one."""
        self.folder.mkdir(parents=True, exist_ok=True)
        with rf.FolderLock(self.folder):
            # Checked again under the lock: another run may have started or ended here since the first check.
            self._check_folder()
            return self._run_locked()

    def _run_locked(self) -> dict[str, list[dict]]:
        train = self.train
        rf.remove_temp_files(self.folder)
        resuming = self.resume and (self.folder / rf.CHECKPOINT).exists()
        if not resuming:  # a fresh start, or a resumed run killed before its first checkpoint: iteration 0
            rf.atomic_text(self.folder / rf.CONFIG, json.dumps(self.config.to_dict(), indent=2) + "\n")
            rf.atomic_text(self.folder / rf.MISSION, dump_yaml(self.mission))
        # Side folders come after config.json: a folder a kill left without its config must hold nothing
        # but temporary files, or --resume could not tell it from someone else's folder.
        for side in self.sides:
            if side.folder != self.folder:
                rf.inside(self.folder, side.folder).mkdir(exist_ok=True)
                rf.remove_temp_files(side.folder)
        if resuming:
            self._load_state()
            if self.iteration < train.iterations:  # config.json records the count it now trains to
                rf.atomic_text(self.folder / rf.CONFIG, json.dumps(self.config.to_dict(), indent=2) + "\n")
        else:
            for side in self.sides:
                side.metrics.truncate_after(0)
        boards = self._open_boards() if self.tensorboard else {}
        progress = Progress(train.population * train.episodes_per_sample * train.iterations, self.episodes,
                            enabled=self.show_progress)
        rows = {side.team: [] for side in self.sides}
        try:
            with open_evaluator(train.backend, {s.team: s.layout for s in self.sides}, train.workers, self.runner,
                                address=train.address, deadline=train.deadline) as pool:
                while self.iteration < train.iterations:
                    for team, row in self._iteration(pool).items():
                        rows[team].append(row)
                        if team in boards:
                            boards[team].write(row)
                    # The total is re-estimated from the rate so far: pool games add episodes, GASS's N_k grows.
                    per_iteration = self.episodes / max(self.iteration, 1)
                    progress.total = max(self.episodes, round(per_iteration * train.iterations))
                    progress.update(self.iteration, train.iterations, self.episodes,
                                    {team: team_rows[-1] for team, team_rows in rows.items()})
        finally:
            progress.close()
            for board in boards.values():
                board.close()
        return rows

    def summary(self) -> list[str]:
        """What the run ends with, a line per side: its last scores, last test, and policy files."""
        lines = []
        for side in self.sides:
            name = f"{side.team}: " if len(self.sides) > 1 else ""
            row = side.last_row or {}
            scores = "" if row.get("train_median") is None else f", train median {row['train_median']:.4g}"
            if row.get("win_rate") is not None:
                scores += f", win rate {row['win_rate']:.0%}"
            if side.last_test is not None:
                test = f"last test median {side.last_test[1]:.4g} at iteration {side.last_test[0]}"
            elif self.train.test_every:
                test = f"no test yet (every {self.train.test_every} iterations)"
            else:
                test = "no tests (--test-every 0)"
            chosen = "" if side.best_iteration is None else f" from iteration {side.best_iteration}"
            lines.append(f"{name}iteration {self.iteration}{scores}; {test}; {side.folder / rf.BEST}{chosen} "
                         f"({RULES[side.best_rule]} {side.best_score:.4g}), {side.folder / rf.LATEST} from "
                         f"iteration {self.iteration}")
        return lines

    def _open_boards(self) -> dict:
        """A TensorBoard log per side, in its folder (RUN/tensorboard alone, RUN/TEAM/tensorboard beside others)."""
        from swarm_evolve.train.tensorboard import FOLDER, TensorBoardLog

        for side in self.sides:
            rf.inside(self.folder, side.folder / FOLDER)
        try:
            return {side.team: TensorBoardLog(side.folder) for side in self.sides}
        except ImportError as error:
            raise TrainError(str(error)) from None

    def _iteration(self, pool: Evaluator) -> dict[str, dict]:
        train, k = self.train, self.iteration
        started = time.perf_counter()
        populations = {side.team: side.optimizer.ask(side.noise(k)) for side in self.sides}
        games = self.pairing.games(k, populations)
        results = pool.evaluate(games.jobs, {t: population_distribution(p) for t, p in populations.items()})
        evaluated = time.perf_counter()
        fitness, before, updates = {}, {}, {}
        for side in self.sides:
            t = side.team
            # A deadline may skip samples (None); see train/skipped.py for what the optimizer is told then.
            scores = [None if results[j] is None else results[j].mean_score(t) for j in games.scored_by[t]]
            fitness[t] = np.array([f for f in scores if f is not None])
            before[t] = side.optimizer.mean.copy()
            told = told_fitness(scores, side.optimizer.mirrored)
            # The novelty-seeking optimizers (optim/novelty.py) are also told what each sample did.
            behaviour = getattr(side.optimizer, "behaviour", None)
            if behaviour is None:
                updates[t] = side.optimizer.tell(populations[t], told)
            else:
                scored = [results[j] for j in games.scored_by[t]]
                updates[t] = side.optimizer.tell(populations[t], told, behaviour=behaviour_matrix(behaviour, scored, t, side.behaviour_frame))
        updated = time.perf_counter()
        self.pairing.told(games, results)
        episodes = sum(len(job.seeds) for job, result in zip(games.jobs, results) if result is not None)
        self.episodes += episodes
        tests = self._test(pool) if train.test_every and (k + 1) % train.test_every == 0 else None
        self.iteration = k + 1
        self.pairing.after(self.iteration, self.sides)
        self.wall_time += time.perf_counter() - started
        rows = {}
        for side in self.sides:
            t = side.team
            test_scores = None if tests is None else tests.scores[t]
            if side.ranks(self.iteration, fitness[t], test_scores):
                self._save_policy(side, rf.BEST, {"best": side.best_record()})
            mean, update = side.optimizer.mean, updates[t]
            rows[t] = {"iteration": self.iteration, "episodes": self.episodes, "wall_time": self.wall_time,
                       **score_stats("train", fitness[t]), **score_stats("test", test_scores),
                       "param_norm": float(np.linalg.norm(mean)),
                       "update_norm": float(np.linalg.norm(mean - before[t])),
                       "sigma_mean": float(update["sigma_mean"]), "sigma_min": float(update["sigma_min"]),
                       "sigma_max": float(update["sigma_max"]),
                       "episodes_per_s": episodes / max(evaluated - started, 1e-12),
                       "episode_time": evaluated - started, "update_time": updated - evaluated,
                       **self.pairing.row(t, games, results, tests),
                       **side.block_metrics(before[t], populations[t].sigma)}
            side.metrics.append(rows[t])
            side.logged(rows[t])
            self._save_policy(side, rf.LATEST)
        self._save_state()
        return rows

    def _test(self, pool: Evaluator):
        """Every side's mean on the run's fixed test seeds, in one job: the first side's mean with the
        others' as its opponents (alone, against the mission's own)."""
        first, *others = self.sides
        job = EpisodeJob(0, first.team, ExplicitMember(first.optimizer.mean),
                         tuple(test_seeds(self.train.seed, self.train.test_episodes)),
                         tuple(Opponent(o.team, ExplicitMember(o.optimizer.mean)) for o in others))
        return pool.evaluate([job])[0]


class Trainer(Training):
    """A solo run: one side, the mission's `optimize` section or one policy network (--policy), scored by its
    team against the mission's own opponents."""

    def __init__(self, config: TrainConfig, resume: bool = False, progress: bool = True, runner=None,
                 tensorboard: bool = False):
        config = check(config)
        if isinstance(config.init, dict):
            raise TrainError("init: TEAM=FILE says which co-evolved team starts from a file; a solo run starts "
                             "from one: --init FILE")
        super().__init__(config, config, resume, progress, runner, tensorboard)
        config = record_mission_settings(config, self.mission, stored_config(self.folder))
        self.config = self.train = config
        target = choose_target(self.sim, config)
        self._check_folder()
        blocks = self.mission.optimize.blocks if self.mission.optimize is not None else ()
        self.sides = [self._side(target.team, target.layout, target.network, self.folder, "",
                                 lambda k: noise_seed_sequence(config.seed, k), config.init, blocks, config, [])]
        self.pairing = Solo(config.seed, config.episodes_per_sample)
        self.target = target

    def run(self) -> list[dict]:
        """Trains up to config.iterations in total; returns the metrics rows written by this call."""
        return self.run_sides()[self.target.team]
