"""Two-team co-evolution (paper Sec. IV-B): each team's policy has its own optimizer; at every iteration
sample i of one team plays sample i of the other, each with its own noise, and each team ranks its own
scores. With an opponent pool (issue #13), a sample plays a frozen past mean of the other team instead,
with probability p.

The run folder holds config.json, mission.yaml and one checkpoint.npz covering both teams (optimizers,
pools, counters); each team's subfolder (runs/NAME/blue/, runs/NAME/red/) holds its metrics.jsonl,
metrics.csv, best.npz and latest.npz. As for one team, a resumed run continues bit for bit.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_evolve import policy as policy_files
from swarm_evolve.evaluate import (EpisodeJob, Evaluator, ExplicitMember, Opponent, episode_seeds, open_evaluator,
                            pool_generator, population_distribution, population_members, team_noise_seed_sequence,
                            test_seeds)
from swarm_evolve.layout import policy_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.mission.dump import dump_yaml
from swarm_evolve.optim import make_optimizer
from swarm_evolve.sim import PolicyInfo, Simulator
from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.config import ConfigError, TrainConfig, check
from swarm_evolve.train.loop import COLUMNS, TrainError, prepare_folder, score_stats
from swarm_evolve.train.opponent_pool import OpponentPool, PoolConfig
from swarm_evolve.train.progress import Progress

# Per team: the single-team columns, then how its samples fared against the current opponent (win, draw,
# mean score margin), its mean against the opponent's mean on the test seeds, and against the pool.
COEV_COLUMNS = COLUMNS + ["win_rate", "draw_rate", "margin_mean", "test_margin", "pool_size", "pool_games",
                          "pool_win_rate", "pool_margin"]


@dataclass(frozen=True)
class CoevolveConfig:
    train: TrainConfig
    pool: PoolConfig = field(default_factory=PoolConfig)

    RESUMABLE = TrainConfig.RESUMABLE

    def _extra(self) -> dict:
        return {"coevolve": True, "pool_prob": self.pool.prob, "pool_every": self.pool.every,
                "pool_size": self.pool.size, "pool_sampling": self.pool.sampling}

    def identity(self) -> dict:
        return {**self.train.identity(), **self._extra()}

    def to_dict(self) -> dict:
        return {**self.train.to_dict(), **self._extra()}


def is_coevolution(folder: Path) -> bool:
    try:
        return bool(json.loads((Path(folder) / rf.CONFIG).read_text()).get("coevolve"))
    except (OSError, ValueError, AttributeError):
        return False


def coevolve_teams(sim: Simulator, config: TrainConfig) -> list[tuple[str, PolicyInfo]]:
    """(team, the policy it runs) for the mission's two teams, in the mission's order."""
    for key in ("policy", "team", "init"):
        if getattr(config, key):
            raise TrainError(f"{key}: --coevolve trains every policy of the mission, each scored by its team; "
                             f"drop --{key}")
    if sim.mission.optimize is not None:
        raise TrainError(f"the optimize section of {sim.mission.source} declares one member; --coevolve trains "
                         f"one policy network per team and does not read it")
    teams = []
    for info in sim.policies.values():
        if len(info.teams) != 1:
            raise TrainError(f"policy '{info.name}' is run by {', '.join(info.teams)}; co-evolution needs each "
                             f"policy run by one team, which scores it")
        teams.append((info.teams[0], info))
    if len(teams) != 2 or teams[0][0] == teams[1][0]:
        raise TrainError(f"mission {sim.mission.name} has {len(teams)} policies "
                         f"({', '.join(f'{i.name} ({t})' for t, i in teams) or 'none'}); co-evolution needs "
                         f"exactly two, run by two different teams")
    return teams


def pair_jobs(teams: tuple[str, str], members: dict, pool_opponents: dict, seeds) -> tuple[list, dict]:
    """The iteration's episode jobs and, per team, the job that scores each of its samples.

    Sample i of each team plays sample i of the other in one episode that scores both (seeds(i)), unless
    either drew a pool member (pool_opponents[team][i], an Opponent, else None): then each plays its own
    episode, against the pool member or the other's sample i, the second on seeds(n + i).
    """
    a, b = teams
    n = len(members[a])
    jobs, scored_by = [], {a: [], b: []}

    def add(side: str, i: int, opponent: Opponent, sample: int) -> int:
        jobs.append(EpisodeJob(len(jobs), side, members[side][i], tuple(seeds(sample)), (opponent,)))
        return len(jobs) - 1

    for i in range(n):
        from_a, from_b = pool_opponents[a][i], pool_opponents[b][i]
        if from_a is None and from_b is None:
            j = add(a, i, Opponent(b, members[b][i]), i)
            scored_by[a].append(j)
            scored_by[b].append(j)
        else:
            scored_by[a].append(add(a, i, from_a or Opponent(b, members[b][i]), i))
            scored_by[b].append(add(b, i, from_b or Opponent(a, members[a][i]), n + i))
    return jobs, scored_by


def margins(result, team: str, other: str) -> np.ndarray:
    """Per episode, the team's score minus its opponent's: > 0 a win, 0 a draw."""
    return np.asarray(result.scores[team]) - np.asarray(result.scores[other])


def _rates(values: list[np.ndarray]) -> tuple:
    if not values:
        return None, None, None
    m = np.concatenate(values)
    return float(np.mean(m > 0)), float(np.mean(m == 0)), float(np.mean(m))


class Coevolver:
    def __init__(self, config: CoevolveConfig, resume: bool = False, progress: bool = True, runner=None):
        self.config = CoevolveConfig(check(config.train), config.pool.check())
        train = self.config.train
        self.folder = Path(train.out)
        self.mission = load_mission(train.mission, list(train.overrides))
        self.sim = Simulator(self.mission)
        pairs = coevolve_teams(self.sim, train)
        self.teams = tuple(t for t, _ in pairs)
        self.other = {self.teams[0]: self.teams[1], self.teams[1]: self.teams[0]}
        self.networks = dict(pairs)
        self.layouts = {t: policy_layout(self.sim, info.name) for t, info in pairs}
        # The noise key of a team is its index in the mission, so it does not depend on the policies' order.
        self.team_index = {t: [s.name for s in self.mission.teams].index(t) for t in self.teams}
        prepare_folder(self.folder, self.config, resume, self.mission)
        self.optimizers = {}
        for t in self.teams:
            try:
                self.optimizers[t] = make_optimizer(train.algo, self.layouts[t].initial(), population=train.population,
                                                    sigma=train.sigma, lr=train.lr, **train.options)
            except ValueError as error:
                raise ConfigError(f"{train.algo}: {error}") from None
        # The paper's plain co-evolution keeps no pool at all.
        self.pools = ({t: OpponentPool(self.layouts[t].size, self.config.pool) for t in self.teams}
                      if self.config.pool.prob > 0 else None)
        self.resume, self.show_progress, self.runner = resume, progress, runner
        self.metrics = {t: rf.MetricsLog(self.folder / t, COEV_COLUMNS) for t in self.teams}
        self.iteration, self.episodes, self.wall_time = 0, 0, 0.0
        self.best_score = dict.fromkeys(self.teams, -np.inf)

    # -- state ----------------------------------------------------------------------------------------
    def _save_state(self) -> None:
        arrays = {}
        for t in self.teams:
            try:
                arrays.update({f"{t}/opt/{k}": np.asarray(v) for k, v in self.optimizers[t].state_dict().items()})
            except NotImplementedError:  # sep-CMA: pycma's state is not arrays; the run cannot be resumed
                pass
            arrays[f"{t}/best_score"] = np.float64(self.best_score[t])
            if self.pools is not None:
                arrays.update(self.pools[t].state(f"pool/{t}"))
        arrays.update(run_seed=np.uint64(self.config.train.seed), iteration=np.int64(self.iteration),
                      episodes=np.int64(self.episodes), wall_time=np.float64(self.wall_time))
        rf.save_checkpoint(self.folder, arrays)

    def _load_state(self) -> None:
        state = rf.load_checkpoint(self.folder)
        if int(state["run_seed"]) != self.config.train.seed:
            raise TrainError(f"{self.folder}: checkpoint has run seed {int(state['run_seed'])}, "
                             f"config {self.config.train.seed}")
        for t in self.teams:
            prefix = f"{t}/opt/"
            if not any(key.startswith(prefix) for key in state):
                raise TrainError(f"{self.folder}: the {self.config.train.algo} optimizer's state cannot be "
                                 f"checkpointed, so this run cannot be resumed")
            self.optimizers[t].load_state_dict({k[len(prefix):]: v for k, v in state.items() if k.startswith(prefix)})
            self.best_score[t] = float(state[f"{t}/best_score"])
            if self.pools is not None:
                self.pools[t].load(f"pool/{t}", state)
        self.iteration = int(state["iteration"])
        self.episodes = int(state["episodes"])
        self.wall_time = float(state["wall_time"])
        for log in self.metrics.values():
            log.truncate_after(self.iteration)

    def _save_policy(self, team: str, name: str) -> None:
        path = self.folder / team / name
        tmp = rf.temp_name(path)
        info = self.networks[team]
        policy_files.save(tmp, self.optimizers[team].mean.astype(np.float32), info.layers, info.activation)
        tmp.replace(path)

    # -- the loop -------------------------------------------------------------------------------------
    def run(self) -> dict[str, list[dict]]:
        """Trains up to the config's iterations in total; returns each team's metrics rows from this call."""
        train = self.config.train
        self.folder.mkdir(parents=True, exist_ok=True)
        rf.remove_temp_files(self.folder)
        resuming = self.resume and (self.folder / rf.CHECKPOINT).exists()
        if not resuming:
            rf.atomic_text(self.folder / rf.CONFIG, json.dumps(self.config.to_dict(), indent=2) + "\n")
            rf.atomic_text(self.folder / rf.MISSION, dump_yaml(self.mission))
        # The team folders come after config.json: a folder a kill left without its config must hold
        # nothing but temporary files, or --resume could not tell it from someone else's folder.
        for team in self.teams:
            (self.folder / team).mkdir(exist_ok=True)
            rf.remove_temp_files(self.folder / team)
        if resuming:
            self._load_state()
        else:
            for log in self.metrics.values():
                log.truncate_after(0)
        progress = Progress(train.population * train.episodes_per_sample * train.iterations, self.episodes,
                            enabled=self.show_progress)
        rows = {t: [] for t in self.teams}
        # Skipping stragglers (--deadline) would leave a pair with one side scored: co-evolution waits for all.
        if train.deadline:
            raise TrainError("deadline: co-evolution scores both teams of every pair, so it takes no --deadline")
        try:
            with open_evaluator(train.backend, self.layouts, train.workers, self.runner, address=train.address) as pool:
                while self.iteration < train.iterations:
                    for t, row in self._iteration(pool).items():
                        rows[t].append(row)
                    # Pool games add episodes, so the total is re-estimated from the rate so far.
                    per_iteration = self.episodes / max(self.iteration, 1)
                    progress.total = max(self.episodes, round(per_iteration * train.iterations))
                    progress.update(self.iteration, train.iterations, self.episodes, rows[self.teams[0]][-1])
        finally:
            progress.close()
        return rows

    def _pool_opponents(self, k: int, n: int) -> dict[str, list]:
        out = {t: [None] * n for t in self.teams}
        if self.pools is None:
            return out
        rng = pool_generator(self.config.train.seed, k)
        for i in range(n):
            for t in self.teams:
                opponent_pool = self.pools[self.other[t]]
                drawn = opponent_pool.draw(rng)
                if drawn is not None:
                    out[t][i] = Opponent(self.other[t], ExplicitMember(opponent_pool.vectors[drawn]))
        return out

    def _iteration(self, pool: Evaluator) -> dict[str, dict]:
        train, k = self.config.train, self.iteration
        started = time.perf_counter()
        populations = {t: self.optimizers[t].ask(team_noise_seed_sequence(train.seed, k, self.team_index[t]))
                       for t in self.teams}
        n = len(populations[self.teams[0]])
        if any(len(p) != n for p in populations.values()):
            raise TrainError(f"iteration {k}: the teams' populations differ in size "
                             f"({', '.join(str(len(p)) for p in populations.values())}); sample i plays sample i")
        members = {t: population_members(p) for t, p in populations.items()}
        pool_sizes = {t: 0 if self.pools is None else len(self.pools[self.other[t]]) for t in self.teams}
        pool_opponents = self._pool_opponents(k, n)
        jobs, scored_by = pair_jobs(self.teams, members, pool_opponents,
                                    lambda sample: episode_seeds(train.seed, k, sample, train.episodes_per_sample))
        results = pool.evaluate(jobs, {t: population_distribution(p) for t, p in populations.items()})
        evaluated = time.perf_counter()
        fitness, against = {}, {}
        for t in self.teams:
            scored = [results[j] for j in scored_by[t]]
            fitness[t] = np.array([r.mean_score(t) for r in scored])
            against[t] = {"current": [], "pool": []}
            for i, r in enumerate(scored):
                kind = "pool" if pool_opponents[t][i] is not None else "current"
                against[t][kind].append(margins(r, t, self.other[t]))
        before = {t: self.optimizers[t].mean.copy() for t in self.teams}
        updates = {t: self.optimizers[t].tell(populations[t], fitness[t]) for t in self.teams}
        updated = time.perf_counter()
        episodes = sum(len(job.seeds) for job in jobs)
        self.episodes += episodes
        tests = self._test(pool) if train.test_every and (k + 1) % train.test_every == 0 else None
        self.iteration = k + 1
        if self.pools is not None and self.iteration % self.config.pool.every == 0:
            for t in self.teams:
                self.pools[t].add(self.iteration, self.optimizers[t].mean)
        elapsed = time.perf_counter() - started
        self.wall_time += elapsed
        rows = {}
        for t in self.teams:
            test_scores = None if tests is None else tests.scores[t]
            ranking = test_scores if train.test_every else fitness[t]
            if ranking is not None and np.median(ranking) > self.best_score[t]:
                self.best_score[t] = float(np.median(ranking))
                self._save_policy(t, rf.BEST)
            win, draw, margin = _rates(against[t]["current"])
            pool_win, _, pool_margin = _rates(against[t]["pool"])
            mean = self.optimizers[t].mean
            rows[t] = {"iteration": self.iteration, "episodes": self.episodes, "wall_time": self.wall_time,
                       **score_stats("train", fitness[t]), **score_stats("test", test_scores),
                       "param_norm": float(np.linalg.norm(mean)),
                       "update_norm": float(np.linalg.norm(mean - before[t])),
                       "sigma_mean": float(updates[t]["sigma_mean"]), "sigma_min": float(updates[t]["sigma_min"]),
                       "sigma_max": float(updates[t]["sigma_max"]),
                       "episodes_per_s": episodes / max(evaluated - started, 1e-12),
                       "episode_time": evaluated - started, "update_time": updated - evaluated,
                       "win_rate": win, "draw_rate": draw, "margin_mean": margin,
                       "test_margin": None if tests is None else float(np.mean(margins(tests, t, self.other[t]))),
                       "pool_size": pool_sizes[t],
                       "pool_games": len(against[t]["pool"]), "pool_win_rate": pool_win, "pool_margin": pool_margin}
            self.metrics[t].append(rows[t])
            self._save_policy(t, rf.LATEST)
            if not (self.folder / t / rf.BEST).exists():  # before the first test, so the file is always there
                self._save_policy(t, rf.BEST)
        self._save_state()
        return rows

    def _test(self, pool: Evaluator):
        """Both means head to head on the run's fixed test seeds: one job scores both teams."""
        a, b = self.teams
        job = EpisodeJob(0, a, ExplicitMember(self.optimizers[a].mean),
                         tuple(test_seeds(self.config.train.seed, self.config.train.test_episodes)),
                         (Opponent(b, ExplicitMember(self.optimizers[b].mean)),))
        return pool.evaluate([job])[0]
