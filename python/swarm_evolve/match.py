"""Head-to-head matches: policies played over many held-out seeds, and the statistics that judge them.

    report = play_match("missions/team_match_small.yaml", {"blue": "a.npz", "red": "b.npz"}, episodes=200)

The first team given is the one judged: its wins, draws and losses (its score above, equal to or below the
best other team's), the win rate's 95 % Wilson interval, and the mean score margin with a percentile
bootstrap 95 % interval. Teams without a policy file run what the mission gives them (scripted defenders,
or a network's initial weights). Seeds come from their own stream (`match_seeds`), never used in training.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile
BOOTSTRAP_RESAMPLES = 10_000
COUNTS = ("kills", "losses", "base_hits")


class MatchError(ValueError):
    """The match cannot be played as asked; the message says why."""


def wilson_interval(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion; unlike p ± z·se it stays in [0, 1] and is not empty
    at 0 or n successes."""
    if n <= 0:
        raise ValueError("the Wilson interval needs at least one trial")
    p, z2 = successes / n, z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z / (1 + z2 / n) * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def bootstrap_interval(values, seed: int = 0, resamples: int = BOOTSTRAP_RESAMPLES,
                       level: float = 0.95) -> tuple[float, float]:
    """Percentile bootstrap interval of the mean: the (1 ± level)/2 quantiles of the means of `resamples`
    resamples with replacement, drawn from `seed` so a report repeats exactly."""
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        raise ValueError("the bootstrap needs at least one value")
    rng = np.random.default_rng(seed)
    means = np.empty(resamples)
    step = max(1, 2_000_000 // values.size)  # resamples per block, so memory stays bounded for long matches
    for start in range(0, resamples, step):
        stop = min(resamples, start + step)
        means[start:stop] = values[rng.integers(0, values.size, size=(stop - start, values.size))].mean(axis=1)
    tail = (1 - level) / 2 * 100
    low, high = np.percentile(means, [tail, 100 - tail])
    return float(low), float(high)


@dataclass(frozen=True)
class MatchReport:
    mission: str
    team: str                        # the team judged
    opponents: dict[str, str]        # every other team: what it ran
    episodes: int
    seed: int
    wins: int
    draws: int
    losses: int
    win_rate: float
    win_rate_ci: tuple[float, float]
    margin_mean: float
    margin_ci: tuple[float, float]
    teams: dict[str, dict[str, float]]  # per team: mean score and mean kills, losses, base hits per episode

    def to_dict(self) -> dict:
        return {k: (list(v) if isinstance(v, tuple) else v) for k, v in self.__dict__.items()}


def summarize(mission: str, team: str, opponents: dict[str, str], seed: int,
              scores: dict[str, list[float]], stats: list[dict]) -> MatchReport:
    """The report from per-episode team scores and statistics (the judged team is `team`)."""
    others = [t for t in scores if t != team]
    if not others:
        raise MatchError(f"mission {mission} has no team besides {team} to play against")
    own = np.asarray(scores[team], dtype=np.float64)
    margin = own - np.max([scores[t] for t in others], axis=0)
    n = int(margin.size)
    wins, draws = int(np.sum(margin > 0)), int(np.sum(margin == 0))
    teams = {t: {"score": float(np.mean(scores[t])),
                 **{c: float(np.mean([episode[t][c] for episode in stats])) for c in COUNTS}} for t in scores}
    return MatchReport(mission, team, opponents, n, seed, wins, draws, n - wins - draws, wins / n,
                       wilson_interval(wins, n), float(np.mean(margin)), bootstrap_interval(margin, seed), teams)


def play_match(mission: str, policies: dict[str, str], episodes: int, workers: int = 1, seed: int = 0,
               overrides: list[str] | None = None, backend: str = "local", address: str = "") -> MatchReport:
    """Plays `policies` ({team or policy name: policy file}; the first is judged) on `episodes` seeds, on
    the local process pool or on Ray (`backend`, `address` as for swarm-evolve): the same results."""
    from swarm_evolve.evaluate import Distribution, EpisodeJob, Opponent, SeededMember, match_seeds, open_evaluator
    from swarm_evolve.layout import policy_layout
    from swarm_evolve.sim import Simulator

    if episodes < 1:
        raise MatchError(f"--episodes must be at least 1, got {episodes}")
    if workers < 1:
        raise MatchError(f"--workers must be at least 1, got {workers}")
    if not 0 <= seed < 2**63:
        raise MatchError(f"--seed must be in [0, 2**63), got {seed}")
    if not policies:
        raise MatchError("give at least one policy: --policy TEAM=POLICY.npz")
    sim = Simulator(mission, overrides or [])
    vectors, files = {}, {}  # team -> (policy name, weights); team -> its file
    for key, path in policies.items():
        (name, weights), = sim.resolve_policies({key: path}).items()  # PolicyError: missing or misfitting file
        teams = sim.policies[name].teams
        if len(teams) != 1:
            raise MatchError(f"policy '{name}' is run by {', '.join(teams)}; a match gives each team its own")
        if teams[0] in vectors:
            raise MatchError(f"team '{teams[0]}' is given two policies")
        vectors[teams[0]] = (name, np.asarray(weights, dtype=np.float64))
        files[teams[0]] = str(path)
    team_names = [t.name for t in sim.mission.teams]
    judged = next(iter(vectors))
    opponents = {}
    for team in team_names:
        if team == judged:
            continue
        running = [i.name for i in sim.policies.values() if team in i.teams]
        if team in vectors:
            opponents[team] = files[team]
        else:
            opponents[team] = f"initial weights of {', '.join(running)}" if running else "the mission's autonomy"
    # Each policy is published once as its side's centre with σ = 0; a job then names only its seed.
    sides = {team: policy_layout(sim, name) for team, (name, _) in vectors.items()}
    distributions = {team: Distribution(w, np.zeros_like(w)) for team, (_, w) in vectors.items()}
    centre = SeededMember(0, 0.0)
    rest = tuple(Opponent(team, centre) for team in vectors if team != judged)
    jobs = [EpisodeJob(i, judged, centre, (s,), rest) for i, s in enumerate(match_seeds(seed, episodes))]
    with open_evaluator(backend, sides, workers, address=address) as pool:
        results = pool.evaluate(jobs, distributions)
    scores = {team: [r.scores[team][0] for r in results] for team in results[0].scores}
    stats = [r.stats[0] for r in results]
    return summarize(sim.mission.name, judged, opponents, seed, scores, stats)

