"""Running episodes: `Simulator(mission).run(seed=...) -> EpisodeResult`."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass
from pathlib import Path

from swarm import _core
from swarm.mission import MissionSpec, load_mission
from swarm.replay import build_replay, save_replay

STAT_NAMES = ("score", "kills", "losses", "base_hits", "ground_collisions", "midair_collisions", "shots", "hits",
              "survivors", "nonfinite")


@dataclass(frozen=True)
class TeamResult:
    score: float
    kills: int
    losses: int
    base_hits: int
    ground_collisions: int
    midair_collisions: int
    shots: int
    hits: int
    survivors: int
    nonfinite: int  # agents removed because their state became non-finite


@dataclass(frozen=True)
class EpisodeResult:
    mission: str
    seed: int
    steps: int
    sim_time: float
    wall_time: float
    teams: dict[str, TeamResult]
    replay: dict | None = None

    def to_dict(self) -> dict:
        return {
            "mission": self.mission,
            "seed": self.seed,
            "steps": self.steps,
            "sim_time": self.sim_time,
            "wall_time": self.wall_time,
            "teams": {name: dataclasses.asdict(stats) for name, stats in self.teams.items()},
        }

    def save_replay(self, path: str | Path) -> None:
        if self.replay is None:
            raise ValueError("this episode was not recorded; run it with record=True")
        save_replay(path, self.replay)


class Simulator:
    """A compiled mission. Compiling happens once; each `run` resets the engine from its seed."""

    def __init__(self, mission: MissionSpec | str | Path, overrides=None):
        if not isinstance(mission, MissionSpec):
            mission = load_mission(mission, overrides)
        elif overrides:
            raise ValueError("overrides apply when loading a mission file; pass a path, or load it with them")
        self.mission = mission
        self._engine = _core.Engine(mission.engine_config())

    @property
    def n_agents(self) -> int:
        return self._engine.n_agent

    def run(self, seed: int | None = None, policies: dict | None = None, record: bool = False) -> EpisodeResult:
        """One episode. `seed` defaults to the mission's run.seed."""
        if policies:
            raise ValueError("this mission has no policy-driven autonomy to take policies "
                             f"(teams given: {', '.join(policies)})")
        seed = self.mission.run.seed if seed is None else int(seed)
        if not 0 <= seed < 2**64:
            raise ValueError(f"seed must be in [0, 2**64), got {seed}")
        start = time.perf_counter()
        raw = self._engine.run(seed, record)
        wall = time.perf_counter() - start
        teams = {name: TeamResult(**{k: stats[k] for k in STAT_NAMES}) for name, stats in raw["teams"].items()}
        replay = None
        if record:
            replay = build_replay(self.mission, self._engine.agent_team, self._engine.agent_kind, raw["replay"])
        return EpisodeResult(self.mission.name, seed, raw["steps"], raw["sim_time"], wall, teams, replay)
