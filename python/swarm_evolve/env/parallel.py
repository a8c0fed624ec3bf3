"""`ParallelEnv`: a mission as a PettingZoo Parallel environment. Python chooses the actions, the engine
flies them: each controlled agent's action goes through the `external` autonomy, which maps it exactly as
`neural` maps its network's outputs, then through the same safety logic, controllers and physics."""

from __future__ import annotations

import copy
from pathlib import Path

import gymnasium
import numpy as np
from gymnasium import spaces
from pettingzoo.utils.env import ParallelEnv as _PettingZooParallelEnv

import swarm_evolve
from swarm_evolve.env import mission as env_mission
from swarm_evolve.env import rewards
from swarm_evolve.env import spaces as env_spaces
from swarm_evolve.env import window
from swarm_evolve.env.events import DEATH_CAUSES, StepEvents
from swarm_evolve.env.frames import FrameRecorder
from swarm_evolve.mission import MissionSpec
from swarm_evolve.sim import mission_spec

ACTION_SIZE = 3  # the policy's outputs: the `external` autonomy's policy_outputs input


def engine_steps_per_action(agent_hz: float | None, dt: float) -> int:
    """How many engine steps one env step spans: the engine's rate (1 / run.dt) over `agent_hz`, which must
    divide it into a whole number; None acts at every engine step."""
    if agent_hz is None:
        return 1
    engine_hz = 1.0 / dt
    number = isinstance(agent_hz, (int, float)) and not isinstance(agent_hz, bool)
    ratio = engine_hz / agent_hz if number and agent_hz > 0 else float("nan")
    steps = round(ratio) if np.isfinite(ratio) else 0
    if steps < 1 or abs(ratio - steps) > 1e-9 * ratio:
        rates = [f"{engine_hz / k:g}" for k in range(1, 11) if abs(engine_hz / k - round(engine_hz / k)) < 1e-9]
        raise ValueError(f"agent_hz must divide the engine's rate of {engine_hz:g} Hz (run.dt {dt:g} s) into a whole "
                         f"number of engine steps, got {agent_hz!r}; for example {', '.join(rates) or f'{engine_hz:g}'}")
    return steps


class ParallelEnv(_PettingZooParallelEnv):
    """Every agent of the `controlled` teams is a PettingZoo agent, named `<team>_<k>` (k counts that team's
    agents in engine order). Agents of other teams keep their mission autonomy; `policies` gives networks
    for their neural entities ({team or policy name: Policy | vector | policy file}), as `swarm-run --policy`.

    reward="team" gives each agent its team's change in J per step; reward="agent" credits kills and base
    hits to the agent that made them and keeps the distance term per agent (see swarm_evolve.env.rewards).
    Actions are the 3 policy outputs, clipped to [-1, 1]. `agent_hz` (as PyFlyt's) makes one env step span
    several engine steps with the same action (the engine's rate 1 / run.dt over agent_hz, a whole number);
    rewards and event counts then cover the whole span. render_mode="rgb_array" records the episode and
    draws its latest frame with the replay viewer's renderer; "human" shows those frames in a live window.
    """

    metadata = {"name": "swarm_v0", "render_modes": ["rgb_array", "human"], "is_parallelizable": True}
    DEATH_CAUSES = DEATH_CAUSES  # the names of infos[agent]["death"]'s codes

    def __init__(self, mission: MissionSpec | str | Path, controlled=("blue",), reward: str = "team",
                 policies: dict | None = None, overrides=None, render_mode: str | None = None,
                 render_size: tuple[int, int] = (640, 480), agent_hz: float | None = None):
        spec = mission_spec(mission, overrides)
        self.controlled = env_mission.check_teams(spec, controlled)
        if render_mode not in (None, *self.metadata["render_modes"]):
            raise ValueError(f"render_mode must be None, 'rgb_array' or 'human', got {render_mode!r}")
        if render_mode == "human":
            window.check_display()
        self.render_mode = render_mode
        self.simulator = swarm_evolve.Simulator(env_mission.with_external(spec, self.controlled))
        model = self.simulator.model
        self._reward = rewards.make(reward, spec, model)
        self._policies = self._opponent_policies(policies)

        team_names = list(model.team_names)
        team_of_row = np.asarray(model.agent_team)
        controlled_index = [team_names.index(t) for t in self.controlled]
        self._rows = np.flatnonzero(np.isin(team_of_row, controlled_index))
        counter = dict.fromkeys(self.controlled, 0)
        names = []
        for row in self._rows:
            team = team_names[team_of_row[row]]
            names.append(f"{team}_{counter[team]}")
            counter[team] += 1
        self.possible_agents = names
        self._row = dict(zip(names, self._rows.tolist()))
        self._team = {name: team_names[team_of_row[row]] for name, row in self._row.items()}
        self._team_names = team_names
        self.agents: list[str] = []
        self._live_rows = self._rows[:0]  # the engine rows of self.agents, in the same order

        obs_space = env_spaces.observation_space(model.obs_size)
        self.observation_spaces = {name: obs_space for name in names}
        self.state_space = env_spaces.state_space(model.n_agent)
        self.action_spaces = {name: spaces.Box(-1.0, 1.0, (ACTION_SIZE,), np.float32) for name in names}

        self._max_steps = model.max_steps
        self._repeat = engine_steps_per_action(agent_hz, model.dt)
        self.metadata = {**self.metadata, "render_fps": 1.0 / (model.dt * self._repeat)}  # one frame per env step
        self._seeds = np.random.default_rng(spec.run.seed)  # episode seeds for reset() without a seed
        self._frames = FrameRecorder(spec, model, render_size) if render_mode is not None else None
        self._window = None  # opened by the first frame of render_mode="human"
        self.episode = None  # the swarm_evolve.Episode being stepped, once reset

    def _opponent_policies(self, policies: dict | None) -> dict:
        for key in policies or {}:
            if key in self.controlled:
                raise ValueError(f"team '{key}' is controlled by the env's actions; `policies` is for the other "
                                 f"teams' neural entities")
        return self.simulator.resolve_policies(policies)

    def observation_space(self, agent: str) -> spaces.Box:
        return self.observation_spaces[self._check_name(agent)]

    def action_space(self, agent: str) -> spaces.Box:
        return self.action_spaces[self._check_name(agent)]

    def state(self) -> np.ndarray:
        """The global state for a centralised critic (MAPPO, QMIX): every agent of the mission, controlled or
        not, by engine row, then the episode's clock; the layout is swarm_evolve.env.spaces.state's."""
        if self.episode is None:
            raise ValueError("no episode yet; call reset()")
        return env_spaces.state(self.episode, self._max_steps)

    def _check_name(self, agent: str) -> str:
        if agent not in self._row:
            raise KeyError(f"no agent '{agent}'; expected one of {', '.join(self.possible_agents)}")
        return agent

    def reset(self, seed: int | None = None, options: dict | None = None):
        """Starts an episode from `seed`. Without one, the seed is drawn from a sequence seeded by the last
        seed given (by the mission's run.seed before any), so a run of resets is reproducible. No options
        are used; any are accepted, as the API requires."""
        self._begin_reset(seed)
        obs = self.episode.observe()
        infos = self._end_reset()
        if self.render_mode == "human":
            self.render()
        return self._observations(obs, self.agents, self._rows), infos

    def step(self, actions: dict):
        if self.episode is not None and not self.agents and isinstance(actions, dict) and not actions:
            # No agent left and no action: nothing happens, as in PettingZoo's own converted envs (SuperSuit's
            # black_death_v3 makes this call once after an episode ends, then resets).
            return {}, {}, {}, {}, {}
        self._check_running()
        live = self.agents
        self._begin_step(self._action_array(actions, live))
        for repeat in range(self._repeat):
            if repeat:
                self.episode.observe()
            self.episode.advance()
            self._collect()
            if self.episode.done:
                break
        obs = self.episode.observe()  # of the state this step ended in, even when the episode has ended
        rows, reward, terminated, truncated, infos = self._end_step()
        if self.render_mode == "human":
            self.render()
        return (self._observations(obs, live, rows), dict(zip(live, reward[rows].tolist())),
                dict(zip(live, terminated.tolist())), dict(zip(live, truncated.tolist())), infos)

    # The phases of reset() and step(), apart so that the vector form (swarm_evolve.env.vector) runs the
    # engine's part of many envs in one call between them.

    def _begin_reset(self, seed: int | None) -> None:
        if seed is not None:
            self._seeds = np.random.default_rng(seed)
        else:
            seed = int(self._seeds.integers(2**63))
        self.episode = self.simulator.episode(seed, self._policies)
        self._reward.reset()
        self.agents, self._live_rows = list(self.possible_agents), self._rows

    def _end_reset(self) -> dict:
        """After the episode's first observation: the infos of reset()."""
        if self._frames is not None:
            self._frames.reset(self.episode)
        none = np.zeros(self.simulator.n_agents, dtype=bool)
        return self._infos(StepEvents.count([], len(none), none), self._team_scores(), self.agents,
                           self._rows)

    def __getstate__(self) -> dict:
        return {**self.__dict__, "_window": None}  # a copy opens a window of its own when it draws

    def _sibling(self) -> "ParallelEnv":
        """Another env of this one's compiled mission and opponents' parameters, with its own episode,
        rewards and seed sequence (the vector form's episodes)."""
        other = copy.copy(self)
        other._reward = copy.deepcopy(self._reward)
        other._seeds = np.random.default_rng(self.simulator.mission.run.seed)
        other.episode, other.agents, other._live_rows = None, [], self._rows[:0]
        return other

    def _live_index(self) -> np.ndarray:
        """The live agents' positions in possible_agents."""
        return np.searchsorted(self._rows, self._live_rows)

    def _check_running(self) -> None:
        if self.episode is None or not self.agents:
            raise ValueError("the episode has ended (or was never started); call reset()")

    def _begin_step(self, actions: np.ndarray) -> None:
        """Writes the live agents' actions (checked, in self.agents' order); the engine steps next."""
        episode = self.episode
        episode.action[self._live_rows] = actions
        self._alive_before = episode.alive.copy()
        self._alive_now = self._alive_before
        self._events = None

    def _collect(self) -> None:
        """After each engine step of an env step: its events, before the next observation clears them."""
        episode = self.episode
        events, alive = episode.events, episode.alive.copy()
        counted = StepEvents.count(events, self.simulator.n_agents, self._alive_now & ~alive)
        self._events = counted if self._events is None else self._events.add(counted)
        self._alive_now = alive
        if self._frames is not None:
            self._frames.record(episode, events)

    def _end_step(self):
        """After the step's last observation: the live agents' rows, every row's reward, and the live
        agents' terminations, truncations and infos; agents that finished leave self.agents."""
        episode, live, rows = self.episode, self.agents, self._live_rows
        team_scores = self._team_scores()
        scores = np.array([team_scores[name] for name in self._team_names])
        alive = self._alive_now
        reward = self._reward.step(scores, episode.pos, alive, self._events)
        truncated_all = episode.done and episode.steps >= self._max_steps
        ended_all = episode.done and not truncated_all
        dead = ~alive[rows]
        finished = dead | ended_all | truncated_all
        if finished.any():
            self.agents = [name for name, gone in zip(live, finished.tolist()) if not gone]
            self._live_rows = rows[~finished]
        return rows, reward, dead | ended_all, ~dead & truncated_all, self._infos(self._events, team_scores, live, rows)

    def _action_array(self, actions: dict, live: list[str]) -> np.ndarray:
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict {{agent: array of {ACTION_SIZE}}}, got {type(actions).__name__}")
        if actions.keys() != set(live):
            self._refuse_agents(actions, live)
        try:
            array = np.array([actions[name] for name in live], dtype=np.float64)
        except (ValueError, TypeError):
            array = None
        if array is None or array.shape != (len(live), ACTION_SIZE):
            shapes = {name: np.shape(actions[name]) for name in live if np.shape(actions[name]) != (ACTION_SIZE,)}
            raise ValueError(f"each action must be {ACTION_SIZE} numbers (shape ({ACTION_SIZE},)); got "
                             + ", ".join(f"{n}: {s}" for n, s in list(shapes.items())[:3]))
        if not np.isfinite(array).all():
            bad = [live[i] for i in np.flatnonzero(~np.isfinite(array).all(axis=1))[:3]]
            raise ValueError(f"actions must be finite; {', '.join(bad)} got NaN or inf")
        return np.clip(array, -1.0, 1.0)

    def _refuse_agents(self, actions: dict, live: list[str]):
        missing = [n for n in live if n not in actions]
        extra = [n for n in actions if n not in live]
        problems = []
        if missing:
            problems.append(f"no action for {', '.join(map(str, missing))}")
        finished = [n for n in extra if n in self._row]
        unknown = [str(n) for n in extra if n not in self._row]
        if finished:
            problems.append(f"{', '.join(finished)} finished earlier in this episode")
        if unknown:
            problems.append(f"no agent named {', '.join(unknown)}")
        raise ValueError(f"actions must hold one action per live agent ({len(live)}): {'; '.join(problems)}")

    @staticmethod
    def _observations(obs: np.ndarray, names: list[str], rows: np.ndarray) -> dict:
        return dict(zip(names, obs[rows]))  # one copy; each agent's observation is a row of it

    def _team_scores(self) -> dict:
        """{team: the metric's J now}, without building the full TeamResults (team_stats() does)."""
        return {team: stats["score"] for team, stats in self.episode._data.score().items()}

    def _infos(self, events: StepEvents, team_scores: dict, names: list[str], rows: np.ndarray) -> dict:
        """Per agent, numbers only (so RL libraries turn them into tensors): this step's shots, hits (shots
        whose hit roll succeeded), kills and base hits, why it died (a code into DEATH_CAUSES, 0 while
        alive), and its team's score so far. The team's other statistics: team_stats()."""
        columns = zip(events.shots[rows].tolist(), events.hits[rows].tolist(), events.kills[rows].tolist(),
                      events.base_hits[rows].tolist(), events.death[rows].tolist())
        return {name: {"shots": shots, "hits": hits, "kills": kills, "base_hits": base_hits, "death": death,
                       "team_score": team_scores[self._team[name]]}
                for name, (shots, hits, kills, base_hits, death) in zip(names, columns)}

    def team_stats(self) -> dict:
        """Every team's statistics so far ({team: swarm_evolve.sim.TeamResult}: score, kills, losses, base
        hits, collisions, shots, hits, survivors, the mean position final_x..z), as `swarm-run` reports them
        at the end."""
        if self.episode is None:
            raise ValueError("no episode yet; call reset()")
        return self.episode.result().teams

    def render(self) -> np.ndarray | None:
        """The latest frame: an (height, width, 3) uint8 array with render_mode="rgb_array"; drawn in the
        window with "human" (which reset() and step() also do), returning None. Without a render mode it
        warns and returns None, as Gymnasium's envs do."""
        if self._frames is None:
            gymnasium.logger.warn("render() was called without a render mode; make the env with "
                                  "render_mode='rgb_array' (frames as arrays) or 'human' (a window)")
            return None
        if self.episode is None:
            raise ValueError("nothing to render before reset()")
        frame = self._frames.frame()
        if self.render_mode == "rgb_array":
            return frame
        if self._window is None:
            self._window = window.Window(self.simulator.mission.name, self.metadata["render_fps"])
        self._window.show(frame)
        return None

    def close(self) -> None:
        if self._window is not None:
            self._window.close()
            self._window = None
        self.episode = None
        self.agents, self._live_rows = [], self._rows[:0]

    def agent_row(self, agent: str) -> int:
        """The engine row of an agent: its index into the episode's state views (env.episode.pos, ...)."""
        return self._row[self._check_name(agent)]
