"""MAPPO on a swarm mission from TorchRL's own pieces (issue #28 §3): the env's vector form as a TorchRL env,
a shared actor whose mean is the engine's own neural policy, a centralised critic on the env's global state,
TorchRL's `Collector`, `GAE` and `ClipPPOLoss`. benchmarks/rl_vs_es.py runs it against ES.

MAPPO is Yu et al. 2022, "The Surprising Effectiveness of PPO in Cooperative Multi-Agent Games" (NeurIPS
Datasets and Benchmarks): PPO (Schulman et al. 2017, clipped surrogate eq. 7) with one actor shared by
the team's agents (parameter sharing) and a critic that reads the global state, advantages by GAE
(Schulman et al. 2016, eq. 16). `MappoSettings`' defaults follow that paper's appendix (its common
hyper-parameters and those of its SMAC runs): clip 0.2, γ 0.99, GAE λ 0.95, Adam with step 5e-4 and
ε 1e-5, gradient norm clipped at 10, an entropy coefficient of 0.01, a Huber value loss, advantages
normalised, 5 epochs over each batch. This project's choices: 4 mini-batches per epoch (the paper advises
few, often 1, on GPU-sized batches); rewards multiplied by a fixed 0.1 in place of the paper's running reward
or value normalisation, so that TorchRL's Huber loss (δ 1) is the paper's δ 10 on the score's scale;
the actor is the engine's 102-200-200-50-3 tanh network, not the paper's 64-unit MLPs with layer norms on
their inputs, so that its mean can be exported and scored by the engine as ES's policy is; the critic
has two layers of 256 tanh units; batches of 16 episodes x 150 steps (24,000 agent transitions).

The actor: loc = the engine's network without its last tanh, a state-independent log standard deviation
per output (TorchRL's AddStateIndependentNormalScale), the action tanh(loc + σ ε) (TanhNormal on [-1, 1],
the env's action space). Its deterministic action tanh(loc) is then the engine network's output, to
float32 rounding (the engine applies tanh at every layer, the last included, by its own tanh), and the actor starts from the engine's
seeded initial weights, the point ES starts from. `export` writes its weights in the engine's layout.

The critic reads the paper's "agent-specific global state": the env's state with a one-hot
of the agent, one value per agent. A time-limit end is treated as terminal: the state holds the episode's
clock, and the objective, as ES's, is the score at the time limit, so no value lies beyond it.
"""

from __future__ import annotations

import dataclasses
import difflib
import functools
from dataclasses import dataclass

import numpy as np
import torch
from tensordict import TensorDict
from tensordict.nn import AddStateIndependentNormalScale, TensorDictModule
from torch import nn
from torchrl.collectors import Collector, MultiSyncCollector
from torchrl.data import Bounded, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase
from torchrl.modules import ProbabilisticActor, TanhNormal
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE
from torchrl.weight_update import SharedMemWeightSyncScheme

from swarm_evolve.env import VectorEnv

GROUP = "blue"


@dataclass(frozen=True)
class MappoSettings:
    """MAPPO's hyper-parameters (see the module's docstring for their sources)."""
    n_envs: int = 16            # episodes stepped together (VectorEnv)
    steps_per_batch: int = 150  # env steps of each episode per batch: 16 x 150 x 10 agents = 24,000 samples
    epochs: int = 5
    minibatches: int = 4
    lr: float = 5e-4
    adam_eps: float = 1e-5
    clip: float = 0.2
    gamma: float = 0.99
    lmbda: float = 0.95
    entropy_coeff: float = 0.01
    max_grad_norm: float = 10.0
    reward_scale: float = 0.1
    init_log_std: float = -0.5  # σ about 0.6 at the start
    critic_cells: tuple[int, ...] = (256, 256)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def parse(cls, items: list[str]) -> "MappoSettings":
        """Settings from KEY=VALUE strings (the study's --mappo): the defaults but for those. A bad key or
        value is one ValueError naming it; every setting but init_log_std is greater than 0."""
        fields = [f.name for f in dataclasses.fields(cls)]
        chosen = {}
        for item in items:
            key, sep, text = item.partition("=")
            if key not in fields or not sep:
                close = difflib.get_close_matches(key, fields, n=1)
                raise ValueError(f"--mappo {item}: expected KEY=VALUE, KEY one of {', '.join(fields)}"
                                 + (f" (did you mean {close[0]}?)" if close else ""))
            default = getattr(cls, key)
            kind = "whole numbers separated by commas" if isinstance(default, tuple) else type(default).__name__
            try:
                value = tuple(int(v) for v in text.split(",")) if isinstance(default, tuple) else type(default)(text)
            except ValueError:
                raise ValueError(f"--mappo {item}: expected {kind}, got {text!r}") from None
            smallest = min(value) if isinstance(value, tuple) else value
            if key != "init_log_std" and not smallest > 0:
                raise ValueError(f"--mappo {item}: expected {kind} greater than 0")
            if key in ("gamma", "lmbda") and value > 1:
                raise ValueError(f"--mappo {item}: expected at most 1")
            chosen[key] = value
        return cls(**chosen)


class SwarmTorchEnv(EnvBase):
    """A `VectorEnv` as a TorchRL env of batch [N]: per agent ("blue", "observation") (N, A, 102), the
    critic's input ("blue", "critic_input") (N, A, state + A), ("blue", "mask") (which agents act now),
    ("blue", "action") (N, A, 3) in [-1, 1], ("blue", "reward") and per-agent done flags (N, A, 1); the
    episode's done (N, 1) at the root. An agent that dies is done at that step; every agent is done when
    its episode ends (a time limit included, as terminal). VectorEnv resets an ended episode at once, so
    the next observations of its last step are already the new episode's first (nothing reads them: the
    step is terminal for every agent), and any reset the collector asks for (of an episode, or of an agent
    that died) hands out the observations as they are.

    Each step's ("episode_score") (N, 1) is blue's score of the episode that ended in it (0 where none
    did), so a batch says what it flew wherever it was collected."""

    def __init__(self, vec: VectorEnv, reward_scale: float, seed: int):
        super().__init__(batch_size=torch.Size([vec.num_envs]), device="cpu")
        self.vec, self.reward_scale = vec, reward_scale
        n, a = vec.num_envs, len(vec.possible_agents)
        obs_size, state_size = vec.observation_space.shape[0], vec.state_space.shape[0]
        self._eye = np.eye(a, dtype=np.float32)
        group = lambda **specs: Composite(**specs, shape=(n, a))  # noqa: E731
        flag = lambda *shape: Categorical(2, shape=shape, dtype=torch.bool)  # noqa: E731
        self.observation_spec = Composite(
            {GROUP: group(observation=Unbounded((n, a, obs_size)), critic_input=Unbounded((n, a, state_size + a)),
                          mask=flag(n, a))}, shape=(n,))
        self.action_spec = Composite({GROUP: group(action=Bounded(-1.0, 1.0, (n, a, 3)))}, shape=(n,))
        self.reward_spec = Composite({GROUP: group(reward=Unbounded((n, a, 1)))}, shape=(n,))
        self.observation_spec["episode_score"] = Unbounded((n, 1))
        self.done_spec = Composite({"done": flag(n, 1), "terminated": flag(n, 1), "truncated": flag(n, 1),
                                    GROUP: group(done=flag(n, a, 1), terminated=flag(n, a, 1))}, shape=(n,))
        self._seed = seed
        self._obs = None

    def _observed(self, obs: np.ndarray) -> TensorDict:
        n, a = obs.shape[:2]
        state = self.vec.state()
        critic = np.concatenate([np.broadcast_to(state[:, None, :], (n, a, state.shape[1])),
                                 np.broadcast_to(self._eye, (n, a, a))], axis=2)
        return TensorDict({GROUP: TensorDict({"observation": torch.from_numpy(obs),
                                              "critic_input": torch.from_numpy(critic),
                                              "mask": torch.from_numpy(self.vec.active())}, [n, a]),
                           "episode_score": torch.zeros((n, 1))}, [n])

    def _reset(self, tensordict=None, **kwargs) -> TensorDict:
        n, a = self.batch_size[0], len(self.vec.possible_agents)
        if self._obs is None:  # the first reset starts every episode; later ones take VectorEnv's restarts
            self._obs, _ = self.vec.reset(seed=self._seed)
        out = self._observed(self._obs)
        zero = torch.zeros((n, 1), dtype=torch.bool)
        out.update({"done": zero, "terminated": zero.clone(), "truncated": zero.clone()})
        out[GROUP].update({"done": torch.zeros((n, a, 1), dtype=torch.bool),
                           "terminated": torch.zeros((n, a, 1), dtype=torch.bool)})
        return out

    def _step(self, tensordict: TensorDict) -> TensorDict:
        actions = tensordict[GROUP, "action"].detach().numpy()
        obs, rewards, terminated, truncated, infos = self.vec.step(actions)
        n = obs.shape[0]
        ended = np.array(["final_observation" in info for info in infos])
        self._obs = obs
        out = self._observed(obs)
        for b in np.flatnonzero(ended):
            out["episode_score"][b] = float(infos[b]["team_stats"][GROUP].score)
        agent_done = (terminated | truncated | ended[:, None])[..., None]
        out[GROUP].update({"reward": torch.from_numpy((rewards * self.reward_scale).astype(np.float32)[..., None]),
                           "done": torch.from_numpy(agent_done), "terminated": torch.from_numpy(agent_done.copy())})
        episode_done = torch.from_numpy(ended[:, None])
        out.update({"done": episode_done, "terminated": episode_done.clone(),
                    "truncated": torch.zeros((n, 1), dtype=torch.bool)})
        return out

    def _set_seed(self, seed: int | None):
        self._seed = seed
        self._obs = None


def make_env(mission, n_envs: int, overrides: tuple[str, ...], reward_scale: float, seed: int) -> SwarmTorchEnv:
    """The env of one collector (picklable, for collectors in worker processes): `n_envs` episodes of
    blue against the mission's red, blue's team reward, the episodes seeded from `seed`."""
    torch.manual_seed(seed)
    vec = VectorEnv(mission, n_envs, controlled=(GROUP,), reward="team", overrides=list(overrides))
    return SwarmTorchEnv(vec, reward_scale, seed)


@dataclass
class Flown:
    """What a run's batches flew: episodes ended (and blue's score in each, since the last `take_scores`),
    engine steps of the episodes (every env slot holds a running one: VectorEnv restarts an ended episode
    at once) and samples (live agents' steps: PPO's transitions)."""
    episodes: int = 0
    engine_steps: int = 0
    samples: int = 0
    scores: list = dataclasses.field(default_factory=list)

    def add(self, batch: TensorDict) -> None:
        done = batch["next", "done"]
        self.episodes += int(done.sum())
        self.scores += batch["next", "episode_score"][done].tolist()
        self.engine_steps += batch.numel()
        self.samples += int(batch[GROUP, "mask"].sum())

    def take_scores(self) -> list[float]:
        scores, self.scores = self.scores, []
        return scores


class CentralCritic(nn.Module):
    """One value per agent from its agent-specific global state (the env's state and its one-hot)."""

    def __init__(self, in_features: int, cells: tuple[int, ...]):
        super().__init__()
        layers, size = [], in_features
        for width in cells:
            layers += [nn.Linear(size, width), nn.Tanh()]
            size = width
        self.net = nn.Sequential(*layers, nn.Linear(size, 1))

    def forward(self, critic_input):
        return self.net(critic_input)


def engine_network(layers: tuple[int, ...], params: np.ndarray) -> nn.Sequential:
    """The engine's MLP without its last tanh, holding `params` (the engine's layout: per layer the weights
    out x in, row-major, then the biases; docs/observations.md)."""
    modules, offset = [], 0
    for k, (n_in, n_out) in enumerate(zip(layers[:-1], layers[1:])):
        linear = nn.Linear(n_in, n_out)
        with torch.no_grad():
            linear.weight.copy_(torch.from_numpy(params[offset : offset + n_in * n_out].reshape(n_out, n_in)))
            offset += n_in * n_out
            linear.bias.copy_(torch.from_numpy(params[offset : offset + n_out]))
            offset += n_out
        modules.append(linear)
        if k < len(layers) - 2:
            modules.append(nn.Tanh())
    if offset != params.size:
        raise ValueError(f"{params.size} parameters do not fit layers {layers}")
    return nn.Sequential(*modules)


def make_actor(layers: tuple[int, ...], params: np.ndarray, init_log_std: float) -> ProbabilisticActor:
    loc = engine_network(layers, np.asarray(params, dtype=np.float32))
    net = nn.Sequential(loc, AddStateIndependentNormalScale(layers[-1], init_value=init_log_std))
    module = TensorDictModule(net, in_keys=[(GROUP, "observation")], out_keys=[(GROUP, "loc"), (GROUP, "scale")])
    return ProbabilisticActor(module, in_keys=[(GROUP, "loc"), (GROUP, "scale")], out_keys=[(GROUP, "action")],
                              distribution_class=TanhNormal,
                              distribution_kwargs={"low": -1.0, "high": 1.0, "tanh_loc": False},
                              return_log_prob=True, log_prob_key=(GROUP, "sample_log_prob"))


def export(actor: ProbabilisticActor) -> np.ndarray:
    """The actor's deterministic action network, tanh(loc), as the engine's float32 parameter vector."""
    loc = actor.module[0].module[0]
    parts = []
    for linear in (m for m in loc if isinstance(m, nn.Linear)):
        parts += [linear.weight.detach().reshape(-1), linear.bias.detach()]
    return torch.cat(parts).numpy().astype(np.float32)


def deterministic_action(actor: ProbabilisticActor, observations: np.ndarray) -> np.ndarray:
    """tanh(loc) for observations (..., 102): what the exported network outputs."""
    with torch.no_grad():
        return torch.tanh(actor.module[0].module[0](torch.from_numpy(np.asarray(observations, np.float32)))).numpy()


class Mappo:
    """One MAPPO run: `collect()` a batch from the env, `update(batch)` PPO's epochs on it."""

    def __init__(self, mission, layers: tuple[int, ...], initial: np.ndarray, settings: MappoSettings, seed: int,
                 overrides=(), collectors: int = 1):
        """`collectors` > 1 collects in that many worker processes (TorchRL's MultiSyncCollector), each
        stepping n_envs / collectors episodes on one thread, while this process waits; 1 collects here."""
        self.settings = s = settings
        if s.n_envs % collectors:
            raise ValueError(f"n_envs {s.n_envs} does not divide among {collectors} collectors")
        torch.manual_seed(seed)
        seeds = np.random.SeedSequence(seed).generate_state(collectors, np.uint64).tolist()
        factories = [functools.partial(make_env, mission, s.n_envs // collectors, tuple(overrides), s.reward_scale,
                                       int(k)) for k in seeds]
        probe = factories[0]() if collectors > 1 else None  # the specs and agents, here
        env = probe or factories[0]()
        self.n_agents = len(env.vec.possible_agents)
        self.actor = make_actor(layers, initial, s.init_log_std)
        critic_in = env.observation_spec[GROUP, "critic_input"].shape[-1]
        self.critic = TensorDictModule(CentralCritic(critic_in, s.critic_cells), in_keys=[(GROUP, "critic_input")],
                                       out_keys=[(GROUP, "state_value")])
        self.gae = GAE(gamma=s.gamma, lmbda=s.lmbda, value_network=self.critic, average_gae=False)
        self.gae.set_keys(reward=(GROUP, "reward"), done=(GROUP, "done"), terminated=(GROUP, "terminated"),
                          value=(GROUP, "state_value"), advantage=(GROUP, "advantage"),
                          value_target=(GROUP, "value_target"))
        self.loss = ClipPPOLoss(self.actor, self.critic, clip_epsilon=s.clip, entropy_coeff=s.entropy_coeff,
                                loss_critic_type="smooth_l1", normalize_advantage=True)
        self.loss.set_keys(reward=(GROUP, "reward"), action=(GROUP, "action"), value=(GROUP, "state_value"),
                           done=(GROUP, "done"), terminated=(GROUP, "terminated"),
                           advantage=(GROUP, "advantage"), value_target=(GROUP, "value_target"),
                           sample_log_prob=(GROUP, "sample_log_prob"))
        self.optimiser = torch.optim.Adam(self.loss.parameters(), lr=s.lr, eps=s.adam_eps)
        frames = s.n_envs * s.steps_per_batch
        if collectors == 1:
            self.collector = Collector(env, self.actor, frames_per_batch=frames, total_frames=-1,
                                       auto_register_policy_transforms=False)
        else:
            probe.close()
            # atomic: the workers fly the weights of the last update_policy_weights_(), never a mix.
            self.collector = MultiSyncCollector(factories, self.actor, frames_per_batch=frames, total_frames=-1,
                                                cat_results=0, num_threads=torch.get_num_threads(),
                                                num_sub_threads=1, auto_register_policy_transforms=False,
                                                use_buffers=True,
                                                weight_sync_schemes={"policy": SharedMemWeightSyncScheme(atomic=True)})
        self._batches = iter(self.collector)
        self.flown = Flown()
        self.updates = 0

    def collect(self) -> TensorDict:
        batch = next(self._batches)
        self.flown.add(batch)
        return batch

    def update(self, batch: TensorDict) -> dict:
        """GAE over the batch ([N, T]), then the epochs of ClipPPOLoss over the live agents' transitions in
        shuffled mini-batches; returns the last mini-batch's loss terms and the actor's mean σ."""
        s = self.settings
        with torch.no_grad():
            self.gae(batch)
        live = batch[GROUP]["mask"]
        samples = TensorDict({GROUP: batch[GROUP][live]}, batch_size=[int(live.sum())])
        size = max(1, samples.batch_size[0] // s.minibatches)
        terms = {}
        for _ in range(s.epochs):
            order = torch.randperm(samples.batch_size[0])
            for start in range(0, size * s.minibatches, size):
                minibatch = samples[order[start : start + size]]
                out = self.loss(minibatch)
                total = out["loss_objective"] + out["loss_critic"] + out["loss_entropy"]
                self.optimiser.zero_grad()
                total.backward()
                nn.utils.clip_grad_norm_(self.loss.parameters(), s.max_grad_norm)
                self.optimiser.step()
                terms = {k: float(out[k].detach()) for k in ("loss_objective", "loss_critic", "loss_entropy")}
        self.collector.update_policy_weights_()
        self.updates += 1
        scale = self.actor.module[0].module[1]
        log_std = next(p for p in scale.parameters())
        return {**terms, "action_std": float(torch.exp(log_std.detach()).mean())}

    def policy(self) -> np.ndarray:
        return export(self.actor)

    def close(self) -> None:
        self.collector.shutdown()
