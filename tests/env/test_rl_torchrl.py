"""TorchRL takes the env (issue #28 §2): PettingZooWrapper builds specs from it (numbers-only infos, finite
bounds, the global state), a rollout runs, and TorchRL's own ClipPPOLoss makes one MAPPO-style update with
a centralised critic on `state`. Needs the rl extra; skipped without it."""

import pytest

torch = pytest.importorskip("torch")
pytest.importorskip("tensordict")
pytest.importorskip("torchrl")

from tensordict.nn import NormalParamExtractor, TensorDictModule  # noqa: E402
from torch import nn  # noqa: E402
from torchrl.envs.libs.pettingzoo import PettingZooWrapper  # noqa: E402
from torchrl.envs.utils import check_env_specs  # noqa: E402
from torchrl.modules import MLP, ProbabilisticActor, TanhNormal  # noqa: E402
from torchrl.objectives import ClipPPOLoss, ValueEstimators  # noqa: E402

from swarm_evolve.env import ParallelEnv  # noqa: E402


pytestmark = pytest.mark.usefixtures("torch_one_thread")


def wrapped(duration=5):
    return PettingZooWrapper(ParallelEnv("base_attack_small", overrides=[f"run.duration={duration}"]),
                             use_mask=True, return_state=True, seed=0)


def test_specs_and_a_rollout():
    env = wrapped()
    check_env_specs(env)
    assert env.observation_spec["state"].shape == (14 * 10 + 1,)
    td = env.rollout(200, break_when_any_done=False)  # four 50-step episodes, reset in between
    assert td.batch_size == (200,)
    assert td["next", "done"].sum() == 4
    mask = td["blue", "mask"]
    assert mask.shape == (200, 10) and mask.any()
    assert set(td["blue", "info"].keys()) == {"shots", "hits", "kills", "base_hits", "death", "team_score"}


class CentralCritic(nn.Module):
    """Every agent's value from the global state (MAPPO's critic)."""

    def __init__(self, state_size: int, n_agents: int):
        super().__init__()
        self.net = MLP(in_features=state_size, out_features=n_agents, num_cells=[32])

    def forward(self, state):
        return self.net(state).unsqueeze(-1)


def test_one_mappo_update_with_clip_ppo_loss():
    env = wrapped()
    n_agents = len(env.group_map["blue"])
    obs_size = env.observation_spec["blue", "observation"].shape[-1]
    spec = env.full_action_spec["blue", "action"]
    actor_net = nn.Sequential(MLP(in_features=obs_size, out_features=2 * 3, num_cells=[32]), NormalParamExtractor())
    actor = ProbabilisticActor(
        TensorDictModule(actor_net, in_keys=[("blue", "observation")], out_keys=[("blue", "loc"), ("blue", "scale")]),
        in_keys=[("blue", "loc"), ("blue", "scale")], out_keys=[("blue", "action")], spec=spec,
        distribution_class=TanhNormal, distribution_kwargs={"low": spec.space.low, "high": spec.space.high},
        return_log_prob=True, log_prob_key=("blue", "sample_log_prob"))
    critic = TensorDictModule(CentralCritic(env.observation_spec["state"].shape[-1], n_agents), in_keys=["state"],
                              out_keys=[("blue", "state_value")])
    with torch.no_grad():
        td = env.rollout(100, policy=actor, break_when_any_done=False)

    loss = ClipPPOLoss(actor, critic)
    loss.set_keys(reward=("blue", "reward"), action=("blue", "action"), value=("blue", "state_value"),
                  done=("blue", "done"), terminated=("blue", "terminated"),
                  sample_log_prob=("blue", "sample_log_prob"))
    loss.make_value_estimator(ValueEstimators.GAE, gamma=0.99, lmbda=0.95)
    with torch.no_grad():
        loss.value_estimator(td, params=loss.critic_network_params, target_params=loss.target_critic_network_params)
    assert td["advantage"].shape == (100, 10, 1)
    terms = loss(td)
    total = terms["loss_objective"] + terms["loss_critic"] + terms["loss_entropy"]
    assert torch.isfinite(total)
    before = [p.detach().clone() for p in loss.parameters()]
    optimiser = torch.optim.Adam(loss.parameters(), lr=1e-3)
    total.backward()
    optimiser.step()
    after = list(loss.parameters())
    assert any(not torch.equal(a, b) for a, b in zip(before, after))
    # The critic is a function of the state alone: its gradient reached it.
    assert all(p.grad is not None for p in critic.parameters())
