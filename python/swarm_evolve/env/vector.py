"""`VectorEnv`: N episodes of one env stepped together. Between the Python halves of each env's step (the
actions written, then rewards and infos), the engine's part runs for all N episodes in one call with the
GIL released (`_core.Lockstep`), every network batched over the live agents of all of them as the batched
rollout batches them. Each episode is the bits the same `ParallelEnv` gives it alone.

Arrays are (N, A, ...) with A = len(possible_agents), agents in possible_agents' order. An ended episode
resets at once (as Stable-Baselines3's vector envs do): its last observations go to
infos[b]["final_observation"], and the observations returned are the new episode's first. An agent that
finished earlier in its episode has zero observations, reward 0 and `active` False until then."""

from __future__ import annotations

import numpy as np

from swarm_evolve import _core
from swarm_evolve.env.parallel import ACTION_SIZE, ParallelEnv


class VectorEnv:
    def __init__(self, mission, n_envs: int, **env_kwargs):
        if not isinstance(n_envs, int) or isinstance(n_envs, bool) or n_envs < 1:
            raise ValueError(f"n_envs must be a whole number >= 1, got {n_envs!r}")
        if env_kwargs.get("render_mode") is not None:
            raise ValueError("the vector form does not render; make one ParallelEnv with render_mode to watch")
        first = ParallelEnv(mission, **env_kwargs)
        # The others share the first's compiled mission and opponents' parameters (so one lockstep batch
        # takes them all) and have their own episode, rewards and seed sequence.
        self.envs = [first] + [first._sibling() for _ in range(n_envs - 1)]
        self.num_envs = n_envs
        self.possible_agents = list(first.possible_agents)
        self.observation_space = first.observation_space(self.possible_agents[0])
        self.action_space = first.action_space(self.possible_agents[0])
        self.state_space = first.state_space
        self.simulator = first.simulator
        self._lockstep = _core.Lockstep(first.simulator.model)
        self._seeds = np.random.default_rng(first.simulator.mission.run.seed)

    def reset(self, seed: int | None = None):
        """Starts every episode; env b from the b-th seed drawn from `seed` (from the last seed given, or
        the mission's run.seed, without one). Returns (observations (N, A, obs_size), infos: N dicts)."""
        if seed is not None:
            self._seeds = np.random.default_rng(seed)
        seeds = self._seeds.integers(2**63, size=self.num_envs)
        for env, episode_seed in zip(self.envs, seeds.tolist()):
            env._begin_reset(episode_seed)
        self._lockstep.observe([env.episode._data for env in self.envs])
        infos = [env._end_reset() for env in self.envs]
        obs = np.zeros((self.num_envs, len(self.possible_agents), self.observation_space.shape[0]), np.float32)
        for b, env in enumerate(self.envs):
            obs[b] = env.episode.obs[env._rows]
        return obs, infos

    def step(self, actions):
        """actions (N, A, 3), clipped to [-1, 1] (a finished agent's are ignored). Returns observations
        (N, A, obs_size), rewards (N, A), terminated (N, A), truncated (N, A), infos (N dicts: each live
        agent's infos, and "final_observation" (A, obs_size) and "team_stats" where the episode ended)."""
        n, a = self.num_envs, len(self.possible_agents)
        actions = np.asarray(actions, dtype=np.float64)
        if actions.shape != (n, a, ACTION_SIZE):
            raise ValueError(f"actions must have shape ({n}, {a}, {ACTION_SIZE}) (envs, agents, outputs), got "
                             f"{actions.shape}")
        if not np.isfinite(actions).all():
            raise ValueError("actions must be finite; got NaN or inf")
        actions = np.clip(actions, -1.0, 1.0)
        for b, env in enumerate(self.envs):
            env._check_running()
            env._begin_step(actions[b, env._live_index()])
        for repeat in range(self.envs[0]._repeat):
            running = [env for env in self.envs if not env.episode.done]
            if repeat:
                self._lockstep.observe([env.episode._data for env in running])
            self._lockstep.advance([env.episode._data for env in running])
            for env in running:
                env._collect()
        self._lockstep.observe([env.episode._data for env in self.envs])

        obs = np.zeros((n, a, self.observation_space.shape[0]), np.float32)
        rewards = np.zeros((n, a))
        terminated, truncated = np.zeros((n, a), bool), np.zeros((n, a), bool)
        infos, ended = [], []
        for b, env in enumerate(self.envs):
            live = env._live_index()
            rows, reward, term, trunc, info = env._end_step()
            obs[b, live] = env.episode.obs[rows]
            rewards[b, live] = reward[rows]
            terminated[b, live], truncated[b, live] = term, trunc
            infos.append(info)
            if not env.agents:
                info["final_observation"] = obs[b].copy()
                info["team_stats"] = env.team_stats()
                ended.append(b)
        if ended:  # ended episodes start again from their env's seed sequence, observed in one call
            for b in ended:
                self.envs[b]._begin_reset(None)
            self._lockstep.observe([self.envs[b].episode._data for b in ended])
            for b in ended:
                env = self.envs[b]
                env._end_reset()
                obs[b] = env.episode.obs[env._rows]
        return obs, rewards, terminated, truncated, infos

    def active(self) -> np.ndarray:
        """(N, A) bool: which agents act in the next step (a finished agent's actions are ignored)."""
        mask = np.zeros((self.num_envs, len(self.possible_agents)), bool)
        for b, env in enumerate(self.envs):
            mask[b, env._live_index()] = True
        return mask

    def state(self) -> np.ndarray:
        """(N, state_size): each episode's global state (ParallelEnv.state)."""
        return np.stack([env.state() for env in self.envs])

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def __getstate__(self) -> dict:
        return {key: value for key, value in self.__dict__.items() if key != "_lockstep"}  # holds no state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._lockstep = _core.Lockstep(self.simulator.model)
