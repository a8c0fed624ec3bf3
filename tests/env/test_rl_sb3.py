"""Stable-Baselines3 trains on the env (issue #28 §2): PPO with one policy shared by every agent, through
SuperSuit as PettingZoo's SB3 tutorial builds it (the vec env of copies made by SuperSuit itself, which
pickles the env), and through the env's own vector form. Needs the rl extra; skipped without it."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")
ss = pytest.importorskip("supersuit")
sb3 = pytest.importorskip("stable_baselines3")

from swarm_evolve.env import ParallelEnv, VectorEnv  # noqa: E402
from swarm_evolve.env.sb3 import SB3VecEnv  # noqa: E402

SHORT = ["run.duration=10"]  # 100-step episodes, so a few thousand agent steps span several


pytestmark = pytest.mark.usefixtures("torch_one_thread")


def train(vec_env, timesteps: int, **ppo):
    model = sb3.PPO("MlpPolicy", vec_env, n_steps=64, batch_size=256, n_epochs=2, device="cpu",
                    policy_kwargs={"net_arch": [64, 64]}, **ppo)
    before = [p.detach().clone() for p in model.policy.parameters()]
    model.learn(total_timesteps=timesteps)
    changed = any(not torch.equal(a, b) for a, b in zip(before, model.policy.parameters()))
    return model, changed


def test_ppo_with_parameter_sharing_through_supersuit():
    env = ss.black_death_v3(ParallelEnv("base_attack_small", overrides=SHORT))
    vec = ss.pettingzoo_env_to_vec_env_v1(env)
    vec = ss.concat_vec_envs_v1(vec, num_vec_envs=2, num_cpus=0, base_class="stable_baselines3")
    assert vec.num_envs == 2 * 10  # two copies of the env, one slot per blue agent
    # No seed= for PPO: SuperSuit 3.11's ConcatVecEnv has no seed() (torch is seeded above).
    model, changed = train(vec, 2500)
    assert model.num_timesteps >= 2500 and changed
    obs = vec.reset()
    actions, _ = model.predict(obs, deterministic=True)
    assert actions.shape == (20, 3) and np.isfinite(actions).all()


def test_ppo_on_the_vector_form():
    vec = SB3VecEnv(VectorEnv("base_attack_small", n_envs=2, overrides=SHORT))
    assert vec.num_envs == 20 and vec.get_attr("render_mode") == [None] * 20
    model, changed = train(vec, 2500, seed=0)
    assert model.num_timesteps >= 2500 and changed


def test_the_vector_form_ends_episodes_as_sb3_expects():
    vec = SB3VecEnv(VectorEnv("base_attack_small", n_envs=2, overrides=SHORT))
    vec.seed(3)
    first = vec.reset()
    assert first.shape == (20, 102)
    for step in range(1, 101):
        vec.step_async(np.tile([0.0, 0.0, 1.0], (20, 1)))
        obs, rewards, dones, infos = vec.step_wait()
        assert rewards.shape == (20,) and rewards.dtype == np.float32
        if step < 100:
            assert not dones.any()
    # The time limit ended both episodes at step 100: every slot is done at once, with its last observation.
    assert dones.all()
    assert all("terminal_observation" in info and info["TimeLimit.truncated"] == (info["terminal_observation"] != 0).any()
               for info in infos)
    assert not np.array_equal(obs, np.stack([info["terminal_observation"] for info in infos]))  # reset already
