"""Two-team co-evolution (paper Sec. IV-B): one side per team, each with its own optimizer; at every
iteration sample i of one team plays sample i of the other, each with its own noise, and each team ranks
its own scores. With an opponent pool (issue #13), a sample plays a frozen past mean of the other team
instead, with probability p. The loop is the solo run's (train/loop.py); this module is the pairing.

The run folder holds config.json, mission.yaml and one checkpoint.npz covering both teams (optimizers,
pools, counters); each team's subfolder (runs/NAME/blue/, runs/NAME/red/) holds its metrics.jsonl,
metrics.csv, best.npz and latest.npz (and tensorboard/). As for one team, a resumed run continues bit for bit.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_evolve.evaluate import (EpisodeJob, ExplicitMember, Opponent, episode_seeds, pool_generator,
                                   population_members, team_noise_seed_sequence)
from swarm_evolve.layout import policy_layout
from swarm_evolve.sim import PolicyInfo, Simulator
from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.config import ConfigError, TrainConfig, TrainError, check
from swarm_evolve.train.loop import Games, Training
from swarm_evolve.train.opponent_pool import OpponentPool, PoolConfig

# Per team, beside the single-team columns: how its samples fared against the current opponent (win, draw,
# mean score margin), its mean against the opponent's mean on the test seeds, and against the pool.
PAIRED_COLUMNS = ["win_rate", "draw_rate", "margin_mean", "test_margin", "pool_size", "pool_games",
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
    for key in ("policy", "team"):
        if getattr(config, key):
            raise TrainError(f"{key}: --coevolve trains every policy of the mission, each scored by its team; "
                             f"drop --{key}")
    if sim.mission.optimize is not None:
        raise TrainError(f"the optimize section of {sim.mission.source} declares one member scored by one team; "
                         f"--coevolve trains one policy network per team, so drop the section (or train it "
                         f"without --coevolve)")
    if config.deadline:
        # Skipping stragglers would leave a pair with one side scored: co-evolution waits for all.
        raise TrainError("deadline: co-evolution scores both teams of every pair, so it takes no --deadline")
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


def team_inits(init, teams: list[str]) -> dict[str, str]:
    """--init for co-evolution: {team: file}, one entry per team that does not start from scratch."""
    if not init:
        return {}
    if not isinstance(init, dict):
        raise ConfigError(f"init: --coevolve starts each team on its own; give --init TEAM=FILE (teams "
                          f"{', '.join(teams)}), once per team")
    unknown = [t for t in init if t not in teams]
    if unknown:
        raise ConfigError(f"init: '{unknown[0]}' is no co-evolved team; expected one of {', '.join(teams)}")
    return dict(init)


def team_settings(train: TrainConfig, policy: str, policies: list[str]) -> TrainConfig:
    """The settings of the side that trains `policy`: the run's, with the `blocks` entries that name it."""
    unknown = [name for name in train.blocks if name not in policies]
    if unknown:
        raise ConfigError(f"blocks.{unknown[0]}: co-evolution trains the networks {', '.join(policies)}, one "
                          f"per team; expected one of them")
    return dataclasses.replace(train, blocks={k: v for k, v in train.blocks.items() if k == policy})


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


@dataclass
class PairedGames(Games):
    pool_opponents: dict  # per team, per sample: the pool member it plays (an Opponent), else None
    pool_sizes: dict      # per team: the size of the pool its samples drew from


class Paired:
    """The pairing of two sides: sample i of one plays sample i of the other, or a member of its pool."""

    def __init__(self, teams: tuple[str, str], sizes: dict[str, int], seed: int, episodes_per_sample: int,
                 pool: PoolConfig):
        self.teams, self.seed, self.m, self.pool_config = teams, seed, episodes_per_sample, pool
        self.other = {teams[0]: teams[1], teams[1]: teams[0]}
        # The paper's plain co-evolution keeps no pool at all.
        self.pools = {t: OpponentPool(sizes[t], pool) for t in teams} if pool.prob > 0 else None

    def _pool_opponents(self, k: int, n: int) -> dict[str, list]:
        out = {t: [None] * n for t in self.teams}
        if self.pools is None:
            return out
        rng = pool_generator(self.seed, k)
        for i in range(n):
            for t in self.teams:
                opponent_pool = self.pools[self.other[t]]
                drawn = opponent_pool.draw(rng)
                if drawn is not None:
                    out[t][i] = Opponent(self.other[t], ExplicitMember(opponent_pool.vectors[drawn]))
        return out

    def games(self, k: int, populations: dict) -> PairedGames:
        n = len(populations[self.teams[0]])
        if any(len(p) != n for p in populations.values()):
            raise TrainError(f"iteration {k}: the teams' populations differ in size "
                             f"({', '.join(str(len(p)) for p in populations.values())}); sample i plays sample i")
        members = {t: population_members(p) for t, p in populations.items()}
        pool_sizes = {t: 0 if self.pools is None else len(self.pools[self.other[t]]) for t in self.teams}
        pool_opponents = self._pool_opponents(k, n)
        jobs, scored_by = pair_jobs(self.teams, members, pool_opponents,
                                    lambda sample: episode_seeds(self.seed, k, sample, self.m))
        return PairedGames(jobs, scored_by, pool_opponents, pool_sizes)

    def told(self, games, results) -> None:
        pass

    def row(self, team: str, games: PairedGames, results: list, tests) -> dict:
        other = self.other[team]
        against = {"current": [], "pool": []}
        for i, j in enumerate(games.scored_by[team]):
            kind = "pool" if games.pool_opponents[team][i] is not None else "current"
            against[kind].append(margins(results[j], team, other))
        win, draw, margin = _rates(against["current"])
        pool_win, _, pool_margin = _rates(against["pool"])
        return {"win_rate": win, "draw_rate": draw, "margin_mean": margin,
                "test_margin": None if tests is None else float(np.mean(margins(tests, team, other))),
                "pool_size": games.pool_sizes[team], "pool_games": len(against["pool"]),
                "pool_win_rate": pool_win, "pool_margin": pool_margin}

    def after(self, iteration: int, sides) -> None:
        if self.pools is not None and iteration % self.pool_config.every == 0:
            for side in sides:
                self.pools[side.team].add(iteration, side.optimizer.mean)

    def metadata(self, team: str) -> dict:
        p = self.pool_config
        return {"coevolve": {"opponent": self.other[team], "pool_prob": p.prob, "pool_every": p.every,
                             "pool_size": p.size, "pool_sampling": p.sampling}}

    def state(self) -> dict:
        arrays = {}
        if self.pools is not None:
            for t in self.teams:
                arrays.update(self.pools[t].state(f"pool/{t}"))
        return arrays

    def load(self, state: dict, iteration: int) -> None:
        if self.pools is not None:
            for t in self.teams:
                self.pools[t].load(f"pool/{t}", state)


class Coevolver(Training):
    """A co-evolution run: one side per team, each in its subfolder, paired by `Paired`."""

    def __init__(self, config: CoevolveConfig, resume: bool = False, progress: bool = True, runner=None,
                 tensorboard: bool = False):
        config = CoevolveConfig(check(config.train), config.pool.check())
        train = config.train
        super().__init__(config, train, resume, progress, runner, tensorboard)
        pairs = coevolve_teams(self.sim, train)
        teams = tuple(t for t, _ in pairs)
        inits = team_inits(train.init, list(teams))
        policies = [info.name for _, info in pairs]
        settings = {t: team_settings(train, info.name, policies) for t, info in pairs}
        folders = {t: rf.side_folder(self.folder, t) for t in teams}
        self._check_folder()
        # The noise key of a team is its index in the mission, so it does not depend on the policies' order.
        index = {t: [s.name for s in self.mission.teams].index(t) for t in teams}
        for t, info in pairs:
            self.sides.append(self._side(t, policy_layout(self.sim, info.name), info, folders[t], f"{t}/",
                                         lambda k, i=index[t]: team_noise_seed_sequence(train.seed, k, i),
                                         inits.get(t, ""), (), settings[t], PAIRED_COLUMNS))
        self.pairing = Paired(teams, {s.team: s.layout.size for s in self.sides}, train.seed,
                              train.episodes_per_sample, config.pool)

    def run(self) -> dict[str, list[dict]]:
        """Trains up to the config's iterations in total; returns each team's metrics rows from this call."""
        return self.run_sides()
