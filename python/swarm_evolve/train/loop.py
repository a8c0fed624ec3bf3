"""The training loop (paper Alg. 1 and 2 around the simulator): ask, evaluate on the pool, tell, log,
checkpoint. A run is a pure function of its config: resuming from a checkpoint continues bit for bit."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from swarm_evolve import build_info, policy as policy_files
from swarm_evolve.evaluate import (EpisodeJob, Evaluator, ExplicitMember, episode_seeds, noise_seed_sequence, open_evaluator,
                            population_distribution, population_jobs, test_seeds)
from swarm_evolve.layout import Layout, mission_layout, policy_layout
from swarm_evolve.layout.files import load_member, save_member
from swarm_evolve.errors import MissionError
from swarm_evolve.mission import MissionSpec, load_mission
from swarm_evolve.mission.dump import content_hash, dump_yaml
from swarm_evolve.sim import PolicyInfo, Simulator
from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.blocks import make_run_optimizer
from swarm_evolve.train.config import TrainConfig, check
from swarm_evolve.train.progress import Progress
from swarm_evolve.train.skipped import told_fitness

SCORE_STATS = ("median", "mean", "q25", "q75", "min", "max")
COLUMNS = (["iteration", "episodes", "wall_time"] + [f"train_{s}" for s in SCORE_STATS]
           + [f"test_{s}" for s in SCORE_STATS]
           + ["param_norm", "update_norm", "sigma_mean", "sigma_min", "sigma_max", "episodes_per_s",
              "episode_time", "update_time", "skipped"])
# Per block, for layouts of several blocks (blockwise or not): the centre's norm and step, the sampling σ.
BLOCK_STATS = ("param_norm", "update_norm", "sigma_mean", "sigma_min", "sigma_max")
# Columns that measure the machine rather than the run; everything else repeats bit for bit.
TIMING_COLUMNS = ("wall_time", "episodes_per_s", "episode_time", "update_time")


class TrainError(ValueError):
    """The run cannot start: the mission, the folder or the settings do not allow it."""


def score_stats(prefix: str, scores) -> dict:
    if scores is None:
        return {f"{prefix}_{s}": None for s in SCORE_STATS}
    scores = np.asarray(scores, dtype=np.float64)
    q25, median, q75 = np.percentile(scores, [25, 50, 75])
    return {f"{prefix}_median": float(median), f"{prefix}_mean": float(scores.mean()), f"{prefix}_q25": float(q25), f"{prefix}_q75": float(q75),
            f"{prefix}_min": float(scores.min()), f"{prefix}_max": float(scores.max())}


@dataclass(frozen=True)
class Target:
    """What is optimized and who scores it: a layout, the team whose score is the fitness, and the policy
    network when the layout is that network alone (its best and latest means are then policy files)."""

    layout: Layout
    team: str
    network: PolicyInfo | None


def choose_target(sim: Simulator, config: TrainConfig) -> Target:
    """The mission's `optimize` section when it has one; otherwise one policy network, as --policy says."""
    if sim.mission.optimize is not None:
        return _optimize_target(sim, config)
    info, team = _choose_policy(sim, config)
    return Target(policy_layout(sim, info.name), team, info)


def _optimize_target(sim: Simulator, config: TrainConfig) -> Target:
    optimize = sim.mission.optimize
    if config.policy:
        raise TrainError(f"policy: the optimize section of {sim.mission.source} declares what is trained; "
                         f"drop --policy")
    if optimize.team and config.team and config.team != optimize.team:
        raise TrainError(f"team: '{config.team}' differs from the optimize section's team '{optimize.team}'")
    team = optimize.team or config.team
    if not team:
        teams = sorted({t for w in optimize.weights for t in sim.policies[w.policy].teams})
        if len(teams) != 1:
            raise TrainError(f"the optimize section of {sim.mission.source} trains networks run by "
                             f"{', '.join(teams) or 'no team'}; name whose score is the fitness with its "
                             f"'team' key or --team")
        team = teams[0]
    layout = mission_layout(sim)
    # A policy file holds one network: the layout must be one shared network, not its per-agent copies.
    first = optimize.weights[0]
    alone = layout.names == (first.policy,) and first.copies == "shared"
    network = sim.policies[first.policy] if alone else None
    return Target(layout, team, network)


def _choose_policy(sim: Simulator, config: TrainConfig) -> tuple[PolicyInfo, str]:
    policies = sim.policies
    if not policies:
        raise TrainError(f"mission {sim.mission.name} has no trainable policy: no entity group runs the "
                         f"'neural' autonomy")
    if config.policy:
        if config.policy not in policies:
            raise TrainError(f"policy: mission has no policy '{config.policy}'; expected one of {', '.join(policies)}")
        info = policies[config.policy]
    elif len(policies) == 1:
        info = next(iter(policies.values()))
    else:
        raise TrainError(f"mission {sim.mission.name} has several policies ({', '.join(policies)}); "
                         f"choose one with --policy")
    if config.team:
        if config.team not in info.teams:
            raise TrainError(f"team: '{config.team}' does not run policy '{info.name}'; "
                             f"expected one of {', '.join(info.teams)}")
        team = config.team
    elif len(info.teams) == 1:
        team = info.teams[0]
    else:
        raise TrainError(f"policy '{info.name}' is run by teams {', '.join(info.teams)}; choose whose score "
                         f"is the fitness with --team")
    return info, team


def prepare_folder(folder: Path, config: TrainConfig, resume: bool, mission: MissionSpec) -> None:
    """Checks that `folder` holds this run (to resume) or nothing yet: the same settings but the resumable
    ones, and the same mission content (wherever its file is now). Temporary files of a write a kill
    interrupted do not count: a folder holding only those (or nothing) is a run killed before it wrote its
    config, so `--resume` starts it."""
    config_path = folder / rf.CONFIG
    if config_path.exists():
        try:
            stored = json.loads(config_path.read_text())
        except (OSError, ValueError) as error:
            raise TrainError(f"{config_path} is unreadable ({error}); start the run again in another --out") from None
        stored_identity = {k: v for k, v in stored.items() if k not in config.RESUMABLE}
        differing = sorted(k for k in set(stored_identity) | set(config.identity())
                           if stored_identity.get(k) != config.identity().get(k))
        if differing:
            changes = "; ".join(f"{k}: {stored_identity.get(k)!r} there, {config.identity().get(k)!r} now"
                                for k in differing)
            raise TrainError(f"{folder} already holds a different run (it differs in: {changes}); only "
                             f"{', '.join(k for k in TrainConfig.RESUMABLE if k not in ('out', 'mission'))} "
                             f"may change when resuming; drop the others or choose another --out")
        check_same_mission(folder, config, mission)
        if not resume:
            raise TrainError(f"{folder} already holds this run; pass --resume to continue it")
    elif not folder.exists():
        if resume:
            raise TrainError(f"{folder} does not exist, so there is no run to resume; start it without --resume")
    elif not folder.is_dir():
        raise TrainError(f"{folder} is a file, not a run folder; choose another --out")
    elif any(not rf.is_temp(p) for p in folder.iterdir()):
        what = "holds no run to resume (no config.json)" if resume else "is not empty and holds no run"
        raise TrainError(f"{folder} {what}; choose another --out")


def check_same_mission(folder: Path, config: TrainConfig, mission: MissionSpec) -> None:
    """The run in `folder` was trained on the mission (overrides applied) that `config` names now, as its
    mission.yaml records it. The record is read by today's schema before comparing, so a field added since
    (at its default) is no difference. A run killed before writing mission.yaml has nothing to compare."""
    stored_path = folder / rf.MISSION
    if not stored_path.exists():
        return
    try:
        stored = dump_yaml(load_mission(stored_path)).splitlines()
    except MissionError as error:
        raise TrainError(f"the run's record of its mission cannot be read: {error}; start the run again in "
                         f"another --out") from None
    now = dump_yaml(mission).splitlines()
    if stored != now:
        line = next((i for i, (a, b) in enumerate(zip(stored, now)) if a != b), min(len(stored), len(now)))
        there = stored[line].strip() if line < len(stored) else "(nothing)"
        here = now[line].strip() if line < len(now) else "(nothing)"
        raise TrainError(f"{folder} was trained on another mission than {config.mission} with its overrides "
                         f"(its {rf.MISSION}): '{there}' there, '{here}' now; resume it with the mission it "
                         f"was trained on, or choose another --out")


class Trainer:
    def __init__(self, config: TrainConfig, resume: bool = False, progress: bool = True, runner=None,
                 tensorboard: bool = False):
        self.config = config = check(config)
        self.folder = Path(config.out)
        self.mission = load_mission(config.mission, list(config.overrides))
        self.sim = Simulator(self.mission)
        self.target = choose_target(self.sim, config)
        prepare_folder(self.folder, config, resume, self.mission)
        if config.init and self.target.network is None:  # a member file; PolicyError naming both layouts
            x0 = load_member(config.init, self.target.layout)
        elif config.init:  # PolicyError, naming both shapes, when the file does not fit the mission
            name = self.target.network.name
            x0 = np.asarray(self.sim.resolve_policies({name: config.init})[name], dtype=np.float64)
        else:
            x0 = self.target.layout.initial()
        blocks = self.mission.optimize.blocks if self.mission.optimize is not None else ()
        self.optimizer = make_run_optimizer(self.target.layout, x0, blocks, config)
        self.resume = resume
        self.show_progress = progress
        self.runner = runner
        self.tensorboard = tensorboard
        self.block_slices = dict(self.target.layout.slices()) if len(self.target.layout.blocks) > 1 else {}
        self.metrics = rf.MetricsLog(self.folder, COLUMNS + [f"{name}/{stat}" for name in self.block_slices
                                                             for stat in BLOCK_STATS])
        self.iteration = 0
        self.episodes = 0
        self.wall_time = 0.0
        self.best_score = -np.inf
        self.skipped: list[float] = []  # per iteration, the fraction of its episodes a deadline skipped
        # The commit the installed package was built from, not the checkout the trainer runs in, which may
        # be the user's own project or none.
        self.commit = build_info.COMMIT

    # -- state ----------------------------------------------------------------------------------------
    def _save_state(self) -> None:
        try:
            arrays = {f"opt/{k}": np.asarray(v) for k, v in self.optimizer.state_dict().items()}
        except NotImplementedError:  # sep-CMA: pycma's state is not arrays; the run cannot be resumed
            arrays = {}
        # The RNG state of a run is its seed and iteration counter: every noise and episode seed is drawn
        # from SeedSequence(run seed, iteration, sample), so nothing else needs saving.
        arrays.update(run_seed=np.uint64(self.config.seed), iteration=np.int64(self.iteration),
                      episodes=np.int64(self.episodes),
                      wall_time=np.float64(self.wall_time), best_score=np.float64(self.best_score),
                      skipped=np.asarray(self.skipped, dtype=np.float64))
        rf.save_checkpoint(self.folder, arrays)

    def _load_state(self) -> None:
        state = rf.load_checkpoint(self.folder)
        if int(state["run_seed"]) != self.config.seed:
            raise TrainError(f"{self.folder}: checkpoint has run seed {int(state['run_seed'])}, config {self.config.seed}")
        if not any(key.startswith("opt/") for key in state):
            raise TrainError(f"{self.folder}: the {self.config.algo} optimizer's state cannot be checkpointed, "
                             f"so this run cannot be resumed")
        self.optimizer.load_state_dict({k[4:]: v for k, v in state.items() if k.startswith("opt/")})
        self.iteration = int(state["iteration"])
        self.episodes = int(state["episodes"])
        self.wall_time = float(state["wall_time"])
        self.best_score = float(state["best_score"])
        # Checkpoints from before the deadline existed skipped nothing.
        self.skipped = [float(f) for f in state.get("skipped", np.zeros(self.iteration))]
        self.metrics.truncate_after(self.iteration)

    def _metadata(self, iteration: int) -> dict:
        """How the policy was trained: what swarm_evolve.sim checks (the mission hash) and what a reader needs."""
        c = self.config
        return {"mission": self.mission.name, "mission_sha256": content_hash(self.mission), "algo": c.algo,
                "settings": {"population": c.population, "sigma": c.sigma, "lr": c.lr, "seed": c.seed,
                             "episodes_per_sample": c.episodes_per_sample, "options": c.options},
                "iterations": iteration, "episodes": self.episodes, "commit": self.commit}

    def _save_policy(self, name: str, params: np.ndarray, iteration: int) -> None:
        path = self.folder / name
        tmp = rf.temp_name(path)
        if self.target.network is not None:
            policy_files.save(tmp, params.astype(np.float32), self.target.network.layers,
                              self.target.network.activation, metadata=self._metadata(iteration))
        else:
            save_member(tmp, self.target.layout, params)
        tmp.replace(path)

    def _block_metrics(self, before: np.ndarray, sigma: np.ndarray) -> dict:
        """Each block's norms and the σ it sampled with this iteration."""
        mean, sigma = self.optimizer.mean, np.broadcast_to(sigma, before.shape)
        row = {}
        for name, where in self.block_slices.items():
            row.update({f"{name}/param_norm": float(np.linalg.norm(mean[where])),
                        f"{name}/update_norm": float(np.linalg.norm(mean[where] - before[where])),
                        f"{name}/sigma_mean": float(np.mean(sigma[where])),
                        f"{name}/sigma_min": float(np.min(sigma[where])),
                        f"{name}/sigma_max": float(np.max(sigma[where]))})
        return row

    # -- the loop -------------------------------------------------------------------------------------
    def run(self) -> list[dict]:
        """Trains up to config.iterations in total; returns the metrics rows written by this call."""
        config = self.config
        self.folder.mkdir(parents=True, exist_ok=True)
        rf.remove_temp_files(self.folder)
        if self.resume and (self.folder / rf.CHECKPOINT).exists():
            self._load_state()
        else:  # a fresh start, or a resumed run killed before its first checkpoint: iteration 0
            rf.atomic_text(self.folder / rf.CONFIG, json.dumps(config.to_dict(), indent=2) + "\n")
            rf.atomic_text(self.folder / rf.MISSION, dump_yaml(self.mission))
            self.metrics.truncate_after(0)
        per_iteration = config.population * config.episodes_per_sample  # N_k may grow for GASS; see below
        progress = Progress(per_iteration * config.iterations, self.episodes, enabled=self.show_progress)
        board = None
        if self.tensorboard:
            from swarm_evolve.train.tensorboard import TensorBoardLog
            try:
                board = TensorBoardLog(self.folder)
            except ImportError as error:
                raise TrainError(str(error)) from None
        rows = []
        try:
            with open_evaluator(config.backend, {self.target.team: self.target.layout}, config.workers, self.runner,
                                address=config.address, deadline=config.deadline) as pool:
                while self.iteration < config.iterations:
                    rows.append(self._iteration(pool))
                    if board:
                        board.write(rows[-1])
                    progress.total = max(progress.total, self.episodes)
                    progress.update(self.iteration, config.iterations, self.episodes, rows[-1])
        finally:
            progress.close()
            if board:
                board.close()
        return rows

    def _iteration(self, pool: Evaluator) -> dict:
        config, k, side = self.config, self.iteration, self.target.team
        started = time.perf_counter()
        population = self.optimizer.ask(noise_seed_sequence(config.seed, k))
        seeds = [episode_seeds(config.seed, k, i, config.episodes_per_sample) for i in range(len(population))]
        results = pool.evaluate(population_jobs(population, seeds, side),
                                {side: population_distribution(population)})
        evaluated = time.perf_counter()
        # A deadline may skip samples (None); see train/skipped.py for what the optimizer is told then.
        scores = [None if r is None else r.mean_score(self.target.team) for r in results]
        fitness = np.array([f for f in scores if f is not None])
        before = self.optimizer.mean.copy()
        update = self.optimizer.tell(population, told_fitness(scores, self.optimizer.mirrored))
        updated = time.perf_counter()
        self.skipped.append(1.0 - fitness.size / len(scores))
        self.episodes += fitness.size * config.episodes_per_sample
        test_scores = None
        if config.test_every and (k + 1) % config.test_every == 0:
            mean = EpisodeJob(0, side, ExplicitMember(self.optimizer.mean),
                              tuple(test_seeds(config.seed, config.test_episodes)))
            test_scores = pool.evaluate([mean])[0].scores[self.target.team]
        # best.npz is the mean with the best test median; without test evaluations, the mean after the
        # iteration with the best training median.
        ranking = test_scores if config.test_every else fitness
        if ranking is not None and np.median(ranking) > self.best_score:
            self.best_score = float(np.median(ranking))
            self._save_policy(rf.BEST, self.optimizer.mean, k + 1)
        self.iteration = k + 1
        elapsed = time.perf_counter() - started
        self.wall_time += elapsed
        row = {"iteration": self.iteration, "episodes": self.episodes, "wall_time": self.wall_time,
               **score_stats("train", fitness), **score_stats("test", test_scores),
               "param_norm": float(np.linalg.norm(self.optimizer.mean)),
               "update_norm": float(np.linalg.norm(self.optimizer.mean - before)),
               "sigma_mean": float(update["sigma_mean"]), "sigma_min": float(update["sigma_min"]),
               "sigma_max": float(update["sigma_max"]),
               "episodes_per_s": fitness.size * config.episodes_per_sample / max(evaluated - started, 1e-12),
               "episode_time": evaluated - started, "update_time": updated - evaluated,
               "skipped": self.skipped[-1], **self._block_metrics(before, population.sigma)}
        self.metrics.append(row)
        self._save_policy(rf.LATEST, self.optimizer.mean, k + 1)
        if not (self.folder / rf.BEST).exists():  # before the first test, so the file is always there
            self._save_policy(rf.BEST, self.optimizer.mean, k + 1)
        self._save_state()
        return row
