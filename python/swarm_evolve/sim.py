"""Running episodes: `Simulator(mission).run(seed=...) -> EpisodeResult`, many at once with `rollout`, or one
step by step with `episode`."""

from __future__ import annotations

import dataclasses
import difflib
import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from swarm_evolve import _core
from swarm_evolve import policy as policy_files
from swarm_evolve.batch import Results, split_rows
from swarm_evolve.errors import MissionError
from swarm_evolve.mission import MissionSpec, catalog, load_mission
from swarm_evolve.mission.limits import check_recording
from swarm_evolve.replay import build_replay, save_replay

STAT_NAMES = _core.STAT_NAMES  # score, counts, final position: the engine's TeamStats is the one list of them
FLOAT_STAT_NAMES = ("score", *_core.POSITION_STAT_NAMES)

# One team's result: `score` (float), then the counts of STAT_NAMES (int) as the engine names them: kills,
# losses, base_hits, ground_collisions, midair_collisions, shots, hits, survivors, and nonfinite (agents
# removed because their state became non-finite); then final_x, final_y, final_z (float, m ENU): the mean
# position at the end of the team's agents that entered, a lost agent counting where it was removed (a
# team none of whose agents entered yet: the mean of their drawn spawn points).
TeamResult = dataclasses.make_dataclass(
    "TeamResult", [(name, float if name in FLOAT_STAT_NAMES else int) for name in STAT_NAMES], frozen=True)
TeamResult.__module__ = __name__


@dataclass(frozen=True)
class EpisodeResult:
    mission: str
    seed: int
    steps: int
    sim_time: float
    wall_time: float
    teams: dict[str, TeamResult]
    replay: dict | None = None
    stage_seconds: dict[str, float] | None = None  # per stage of the step, when run with profile=True
    groups: dict[str, TeamResult] = dataclasses.field(default_factory=dict)  # per entity group, by its name

    def to_dict(self) -> dict:
        return {
            "mission": self.mission,
            "seed": self.seed,
            "steps": self.steps,
            "sim_time": self.sim_time,
            "wall_time": self.wall_time,
            "teams": {name: dataclasses.asdict(stats) for name, stats in self.teams.items()},
            "groups": {name: dataclasses.asdict(stats) for name, stats in self.groups.items()},
        }

    def save_replay(self, path: str | Path) -> None:
        if self.replay is None:
            raise ValueError("this episode was not recorded; run it with record=True")
        save_replay(path, self.replay)


@dataclass(frozen=True)
class PolicyInfo:
    """A policy network of the compiled mission and who runs it."""

    name: str
    layers: tuple[int, ...]
    activation: str
    n_params: int
    teams: tuple[str, ...]  # teams with agents that run it
    n_agents: int
    copies: int = 1  # per-agent copies: n_params holds every copy's parameters, end to end

    @property
    def shape(self) -> str:
        return policy_files.layer_string(self.layers)


def _engine_gains(gains: Mapping | None) -> list[tuple[int, str, str, float]]:
    """{GainTarget or (entity, slot, parameter): value} as the engine takes them."""
    out = []
    for target, value in (gains or {}).items():
        key = (target.entity, target.slot, target.param) if hasattr(target, "slot") else target
        if not (isinstance(key, tuple) and len(key) == 3):
            raise ValueError(f"gain key {target!r}: expected a GainTarget or an (entity, slot, parameter) triple")
        entity, slot, param = key
        out.append((int(entity), str(slot), str(param), float(value)))
    return out


def mission_spec(mission: MissionSpec | str | Path, overrides=None) -> MissionSpec:
    """A loaded mission as given, else the mission file at a path or the packaged mission of a name
    ("base_attack_small"), as the CLIs take them; raises MissionError, with the nearest packaged name, for
    a name that is neither."""
    if isinstance(mission, MissionSpec):
        if overrides:
            raise ValueError("overrides apply when loading a mission file; pass a path, or load it with them")
        return mission
    path = catalog.resolve_mission(str(mission))
    bare = Path(path)
    if not bare.exists() and len(bare.parts) == 1 and bare.suffix.lower() in ("", *catalog.SUFFIXES):
        names = list(catalog.packaged_missions())
        close = difflib.get_close_matches(bare.stem, names, n=1)
        if close or not bare.suffix:  # a file name with nothing like it packaged: "mission file not found"
            hint = f"did you mean '{close[0]}'? " if close else ""
            raise MissionError(f"{mission}: mission not found, neither a file nor a packaged mission's name ({hint}"
                               f"packaged: {', '.join(names)})", file=str(mission))
    return load_mission(path, overrides)


class Simulator:
    """A compiled mission. Compiling happens once; each `run` resets the engine from its seed.

    `mission` is a MissionSpec, a mission file's path or a packaged mission's name (see `mission_spec`)."""

    def __init__(self, mission: MissionSpec | str | Path, overrides=None):
        mission = mission_spec(mission, overrides)
        self.mission = mission
        try:
            self._model = _core.Model(mission.engine_config())
        except ValueError as error:
            # Checks only the engine can make (e.g. a policy's layers against the observation size) are
            # mission errors too: one line at the CLI, not a traceback.
            raise MissionError(f"{mission.source}: {error}", file=mission.source) from None
        self.__setstate__({"mission": mission, "model": self._model})

    def __getstate__(self) -> dict:
        # The mission and its compiled Model (which pickles as the configuration it was compiled from);
        # the buffers run() and rollout() reuse are made again, as they hold nothing between calls.
        return {"mission": self.mission, "model": self._model}

    def __setstate__(self, state: dict) -> None:
        self.mission, self._model = state["mission"], state["model"]
        self._policies = {p["name"]: PolicyInfo(p["name"], tuple(p["layers"]), p["activation"], p["n_params"],
                                                tuple(p["teams"]), p["n_agents"], p["copies"])
                          for p in self._model.policies}
        self._data = _core.Data(self._model)  # reused by run(): reset per seed
        self._batch = None                    # a _core.Rollout, made on the first rollout()

    @property
    def n_agents(self) -> int:
        return self._model.n_agent

    @property
    def model(self):
        """The compiled mission (`swarm_evolve._core.Model`): immutable, shared by every episode."""
        return self._model

    @property
    def policies(self) -> dict[str, PolicyInfo]:
        """Every policy network of the mission: its blocks, plus 'default' when a neural entity names none."""
        return dict(self._policies)

    def initial_params(self, name: str):
        """The network's seeded initial parameters (LeCun-uniform from the mission's run.seed), float32."""
        self._policy_info(name, name)
        return self._model.initial_policy(name)

    def resolve_policies(self, policies: dict | None) -> dict:
        """Maps {team or policy name: Policy | parameter vector | policy file path} to {policy name: float32
        vector}, checking each against the mission's network; raises PolicyError naming both shapes."""
        out, given_as = {}, {}
        for key, value in (policies or {}).items():
            name = self._policy_name(str(key))
            if name in out:
                raise policy_files.PolicyError(f"'{key}' and '{given_as[name]}' both set policy '{name}'")
            out[name] = self._fit(key, self._policy_info(key, name), value)
            given_as[name] = key
        return out

    def _policy_info(self, key: str, name: str) -> PolicyInfo:
        info = self.policies.get(name)
        if info is None:
            raise policy_files.PolicyError(f"mission {self.mission.name} has no policy or neural team '{key}'"
                                           f" (policies: {', '.join(self.policies) or 'none'}; teams running one: "
                                           f"{', '.join(self._team_policies()) or 'none'})")
        return info

    def _team_policies(self) -> dict[str, list[str]]:
        teams: dict[str, list[str]] = {}
        for info in self.policies.values():
            for team in info.teams:
                teams.setdefault(team, []).append(info.name)
        return teams

    def _policy_name(self, key: str) -> str:
        """A key names a policy directly, or a team whose neural entities all run one policy."""
        team_names = [t.name for t in self.mission.teams]
        running = self._team_policies().get(key, [])
        if key in team_names and key not in self.policies:
            if not running:
                raise policy_files.PolicyError(f"team '{key}' has no neural entities to run a policy")
            if len(running) > 1:
                raise policy_files.PolicyError(f"team '{key}' runs several policies ({', '.join(running)}); "
                                               "give each by its policy name")
            return running[0]
        if key in team_names and running and running != [key]:
            raise policy_files.PolicyError(f"'{key}' is both a team (running {', '.join(running)}) and a policy; "
                                           "rename one of them")
        return key

    def _fit(self, key, info: PolicyInfo, value):
        if isinstance(value, (str, Path)):  # its layers checked before its parameters are read
            value = policy_files.load(value, (info.layers, info.activation), f"mission policy '{info.name}'")
        if isinstance(value, policy_files.Policy):
            what = value.describe()
            if value.layers != info.layers or value.activation != info.activation:
                raise policy_files.PolicyError(
                    f"{what} has layers {value.shape} {value.activation} but mission policy '{info.name}' needs "
                    f"{info.shape} {info.activation}")
            if value.obs_version != policy_files.OBS_VERSION:
                raise policy_files.PolicyError(
                    f"{what} was trained on observation version {value.obs_version} but the engine computes "
                    f"version {policy_files.OBS_VERSION}")
            self._warn_other_mission(value)
            return value.params
        params = np.ascontiguousarray(value, dtype=np.float32)
        if params.ndim != 1 or params.size != info.n_params:
            raise policy_files.PolicyError(
                f"parameters for '{key}' have shape {params.shape} but mission policy '{info.name}' "
                f"({info.shape}) needs {info.n_params}")
        return params

    def _warn_crowded(self, seed: int, crowded: list[int]) -> None:
        """The volume check (mission/checks.py) bounds how many agents min_spacing apart fit a spawn box; below
        that bound random draws can still fail to find room for some, and they keep a too-close spawn: say so."""
        for entity, count in zip(self.mission.entities, crowded):
            if count:
                warnings.warn(f"mission {self.mission.name}, seed {seed}: entity group {entity.name}: {count} of "
                              f"{entity.count} agents spawned closer than min_spacing {entity.min_spacing:g} m to "
                              f"another (reset's draws found no free place); a larger spawn box, fewer "
                              f"agents or a smaller min_spacing", stacklevel=3)

    def _warn_other_mission(self, policy: policy_files.Policy) -> None:
        """A policy runs on any mission its shape fits, but one trained elsewhere may fly badly: say so."""
        trained_on = policy.metadata.get("mission_sha256")
        if not trained_on:
            return
        from swarm_evolve.mission.dump import content_hash

        if trained_on != content_hash(self.mission):
            warnings.warn(f"{policy.describe()} was trained on another mission: mission "
                          f"{policy.metadata.get('mission', '?')} with content hash {trained_on[:12]}, and this "
                          f"mission {self.mission.name} (changed or overridden) has {content_hash(self.mission)[:12]};"
                          f" it may fly badly here", stacklevel=4)

    def run(self, seed: int | None = None, policies: dict | None = None, record: bool = False,
            profile: bool = False, gains: Mapping | None = None) -> EpisodeResult:
        """One episode. `seed` defaults to the mission's run.seed; `profile` times each stage of the step.

        `policies` maps a team name (the policy its neural entities run) or a policy name to a Policy, a flat
        float32 vector or a policy file path; networks not given run their seeded initial parameters.
        `gains` maps a `GainTarget` or an (entity, slot, parameter) triple to the value this episode's plugin
        runs with in place of the mission's (a tunable parameter, within its bounds; `layout.gain_values`
        gives a member's): the episode equals one on the mission with those values written in, and the
        compiled mission is not changed.
        """
        params = self.resolve_policies(policies)
        seed = self._seed(seed)
        if record:
            check_recording(self.mission)
        self._data.reset_policies()
        for name, values in params.items():
            self._data.set_policy(name, values)
        self._data.set_gains(_engine_gains(gains))
        start = time.perf_counter()
        raw = self._data.run(seed, record, profile)
        return self._result(seed, raw, time.perf_counter() - start)

    def rollout(self, members: list[dict | None] | Mapping, seeds: list[int], record: bool = False,
                gains: list[Mapping | None] | None = None) -> Results:
        """Episode b plays `members[b]` (a `policies` mapping, as `run` takes) with `gains[b]` (as `run` takes
        them; none by default) on `seeds[b]`, all B episodes in lockstep with the GIL released. Each network
        runs one matrix product per layer over the live agents of every episode that gives it the same
        parameters, with a summation order fixed per output, so each result equals
        `run(seeds[b], members[b], gains=gains[b])` to the bit, whatever B and its batch mates.
        `members` may also be one mapping of (B, P) arrays, row b for episode b (e.g. {"blue":
        pop.members()}). Each result's wall_time is the batch's divided by B; the list's `scores(team)` is
        the (B,) array of that team's scores (swarm_evolve/batch.py)."""
        if isinstance(members, Mapping):
            members = split_rows(members, len(seeds))
        if len(members) != len(seeds):
            raise ValueError(f"{len(members)} members for {len(seeds)} seeds")
        if gains is not None and len(gains) != len(seeds):
            raise ValueError(f"{len(gains)} gain mappings for {len(seeds)} seeds")
        seeds = [self._seed(s) for s in seeds]
        if record:
            check_recording(self.mission, len(seeds))
        resolved = [self.resolve_policies(member) for member in members]
        if self._batch is None:
            self._batch = _core.Rollout(self._model)
        engine_gains = [_engine_gains(g) for g in gains] if gains is not None else []
        start = time.perf_counter()
        raws = self._batch.run(seeds, resolved, record, engine_gains)
        wall = (time.perf_counter() - start) / max(1, len(seeds))
        return Results(self._result(seed, raw, wall) for seed, raw in zip(seeds, raws))

    def episode(self, seed: int | None = None, policies: dict | None = None, gains: Mapping | None = None):
        """One episode to step from Python (`swarm_evolve.Episode`): observe, read or write, advance.
        `policies` and `gains` as `run` takes them."""
        from swarm_evolve.episode import Episode

        data = _core.Data(self._model)
        for name, values in self.resolve_policies(policies).items():
            data.set_policy(name, values)
        data.set_gains(_engine_gains(gains))
        seed = self._seed(seed)
        data.reset(seed)
        return Episode(self, data, seed)

    def _seed(self, seed: int | None) -> int:
        seed = self.mission.run.seed if seed is None else int(seed)
        if not 0 <= seed < 2**64:
            raise ValueError(f"seed must be in [0, 2**64), got {seed}")
        return seed

    def _result(self, seed: int, raw: dict, wall: float) -> EpisodeResult:
        self._warn_crowded(seed, raw.get("spawn_crowded", ()))  # run and rollout report it; Episode does not
        teams = {name: TeamResult(**{k: stats[k] for k in STAT_NAMES}) for name, stats in raw["teams"].items()}
        groups = {name: TeamResult(**{k: stats[k] for k in STAT_NAMES}) for name, stats in raw["groups"].items()}
        replay = None
        if "replay" in raw:
            replay = build_replay(self.mission, self._model.agent_team, self._model.agent_kind, raw["replay"],
                                  self._model.agent_group)
        return EpisodeResult(self.mission.name, seed, raw["steps"], raw["sim_time"], wall, teams, replay,
                             raw.get("stage_seconds"), groups)
