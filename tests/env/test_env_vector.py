"""The vector form (issue #28 §1): N episodes stepped in one engine call are, each, the bits one ParallelEnv
gives the same seed and actions, through agent deaths, episode ends and the automatic resets."""

import pickle

import numpy as np
import pytest

from swarm_evolve.env import ParallelEnv, VectorEnv

CASES = {
    # red's defenders keep their autonomy; blue acts
    "base_attack_small": dict(mission="base_attack_small", overrides=["run.duration=6"]),
    # red runs a network (batched across the episodes by the lockstep), blue acts, credited per agent
    "team_match_small": dict(mission="team_match_small", overrides=["run.duration=6"], reward="agent",
                             policies={"red": None}),
}


def make_kwargs(case):
    kwargs = dict(CASES[case])
    if "policies" in kwargs:  # a network for red that is not its initial one
        probe = ParallelEnv(kwargs["mission"])
        params = probe.simulator.initial_params(probe.simulator.mission.policies[0].name) * np.float32(2.0)
        kwargs["policies"] = {"red": params}
    return kwargs


@pytest.mark.parametrize("case", list(CASES))
def test_each_episode_is_the_one_a_single_env_gives(case):
    kwargs = make_kwargs(case)
    n = 3
    vector = VectorEnv(n_envs=n, **kwargs)
    singles = [ParallelEnv(**kwargs) for _ in range(n)]
    seeds = np.random.default_rng(5).integers(2**63, size=n).tolist()  # the vector form's draw from seed 5
    obs, _ = vector.reset(seed=5)
    for b, env in enumerate(singles):
        single_obs, _ = env.reset(seed=seeds[b])
        assert obs[b].tobytes() == np.stack([single_obs[a] for a in env.possible_agents]).tobytes()
    rng = np.random.default_rng(0)
    ends = 0
    for _ in range(100):  # past the first episodes' ends, into the episodes they reset to
        actions = rng.uniform(-1.2, 1.2, (n, len(vector.possible_agents), 3))
        active = vector.active()
        obs, rewards, terminated, truncated, infos = vector.step(actions)
        for b, env in enumerate(singles):
            if not env.agents:
                env.reset()
            live = list(env.agents)
            assert [env.possible_agents.index(a) for a in live] == np.flatnonzero(active[b]).tolist()
            o, r, te, tr, info = env.step({a: actions[b, env.possible_agents.index(a)] for a in live})
            index = [env.possible_agents.index(a) for a in live]
            expected_obs = np.stack([o[a] for a in live])
            got_obs = infos[b]["final_observation"][index] if not env.agents else obs[b, index]
            assert got_obs.tobytes() == expected_obs.tobytes()
            assert rewards[b, index].tolist() == [r[a] for a in live]
            assert terminated[b, index].tolist() == [te[a] for a in live]
            assert truncated[b, index].tolist() == [tr[a] for a in live]
            assert {a: infos[b][a] for a in live} == info
            if not env.agents:
                ends += 1
                assert infos[b]["team_stats"] == env.team_stats()
    assert ends >= n  # every episode ended at least once and went on from a reset


def test_bad_actions_are_one_clear_error():
    vector = VectorEnv("base_attack_small", n_envs=2)
    vector.reset(seed=1)
    with pytest.raises(ValueError, match=r"shape \(2, 10, 3\)"):
        vector.step(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="finite"):
        vector.step(np.full((2, 10, 3), np.nan))
    with pytest.raises(ValueError, match="n_envs"):
        VectorEnv("base_attack_small", n_envs=0)


def test_the_vector_form_pickles_mid_episode():
    vector = VectorEnv("base_attack_small", n_envs=2, overrides=["run.duration=5"])
    vector.reset(seed=2)
    actions = np.full((2, 10, 3), 0.3)
    for _ in range(20):
        vector.step(actions)
    copied = pickle.loads(pickle.dumps(vector))
    for _ in range(40):
        a, b = vector.step(actions), copied.step(actions)
        for x, y in zip(a[:4], b[:4]):
            assert x.tobytes() == y.tobytes()
