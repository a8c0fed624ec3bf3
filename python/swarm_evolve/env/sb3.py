"""The vector form as a Stable-Baselines3 VecEnv: `SB3VecEnv(VectorEnv(mission, N))` has N x A slots, one
per agent of each episode, so one shared policy drives every agent (parameter sharing), as SuperSuit's
pettingzoo_env_to_vec_env_v1 after black_death_v3 lays them out: an agent that finished early sees zeros
and gets reward 0 until its episode ends, when every slot of that episode is done at once (with its
"terminal_observation", and "TimeLimit.truncated" where the time limit ended it) and starts again.

Needs the rl extra (stable-baselines3)."""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecEnv

from swarm_evolve.env.vector import VectorEnv


class SB3VecEnv(VecEnv):
    def __init__(self, venv: VectorEnv):
        self.venv = venv
        self._agents = len(venv.possible_agents)
        self._actions = None
        super().__init__(venv.num_envs * self._agents, venv.observation_space, venv.action_space)

    def _flat(self, array: np.ndarray) -> np.ndarray:
        return array.reshape(self.num_envs, *array.shape[2:])

    def reset(self):
        seed = self._seeds[0]  # VecEnv.seed(s) sets slot i to s + i: the vector form draws its seeds from s
        obs, _ = self.venv.reset(seed)
        self._reset_seeds()
        return self._flat(obs)

    def step_async(self, actions) -> None:
        self._actions = np.asarray(actions).reshape(self.venv.num_envs, self._agents, -1)

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self.venv.step(self._actions)
        dones = np.zeros((self.venv.num_envs, self._agents), bool)
        slot_infos = [{} for _ in range(self.num_envs)]
        for b, info in enumerate(infos):
            if "final_observation" not in info:
                continue
            dones[b] = True
            for a in range(self._agents):
                slot_infos[b * self._agents + a] = {"terminal_observation": info["final_observation"][a],
                                                    "TimeLimit.truncated": bool(truncated[b, a])}
        return self._flat(obs), self._flat(rewards).astype(np.float32), self._flat(dones), slot_infos

    def close(self) -> None:
        self.venv.close()

    def _envs(self, indices):
        """The ParallelEnv of each slot (an episode's slots share one)."""
        slots = range(self.num_envs) if indices is None else [indices] if isinstance(indices, int) else indices
        return [self.venv.envs[i // self._agents] for i in slots]

    def get_attr(self, attr_name: str, indices=None) -> list:
        return [getattr(env, attr_name) for env in self._envs(indices)]

    def set_attr(self, attr_name: str, value, indices=None) -> None:
        for env in self._envs(indices):
            setattr(env, attr_name, value)

    def env_method(self, method_name: str, *method_args, indices=None, **method_kwargs) -> list:
        return [getattr(env, method_name)(*method_args, **method_kwargs) for env in self._envs(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None) -> list[bool]:
        return [False] * len(self._envs(indices))
