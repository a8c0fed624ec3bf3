"""Policy files: round trip, damaged files, and fitting a file to a mission."""

import numpy as np
import pytest

from swarm_evolve import policy
from swarm_evolve.policy import Policy, PolicyError
from swarm_evolve.sim import Simulator
from tests.policy.conftest import NEURAL_SMALL

SMALL_LAYERS = (102, 64, 3)


def random_params(layers, seed=0):
    return np.random.default_rng(seed).normal(0, 0.1, policy.n_params(layers)).astype(np.float32)


def test_round_trip(tmp_path):
    params = random_params(policy.DEFAULT_LAYERS)
    path = policy.save(tmp_path / "p.npz", params, policy.DEFAULT_LAYERS, activation="tanh", obs_version=1)
    loaded = policy.load(path)
    assert loaded.params.dtype == np.float32
    np.testing.assert_array_equal(loaded.params, params)
    assert loaded.layers == policy.DEFAULT_LAYERS and loaded.activation == "tanh" and loaded.obs_version == 1
    assert loaded.source == str(path)


def test_save_writes_exactly_the_given_path(tmp_path):
    path = policy.save(tmp_path / "weights.policy", random_params(SMALL_LAYERS), SMALL_LAYERS, "relu")
    assert path.exists() and not (tmp_path / "weights.policy.npz").exists()
    assert policy.load(path).activation == "relu"


def test_files_open_without_pickle(tmp_path):
    path = policy.save(tmp_path / "p.npz", random_params(SMALL_LAYERS), SMALL_LAYERS)
    with np.load(path, allow_pickle=False) as archive:
        assert {"params", "layers", "activation", "obs_version"} <= set(archive.files)


def test_missing_file(tmp_path):
    with pytest.raises(PolicyError, match=r"policy file .*nope\.npz: no such file"):
        policy.load(tmp_path / "nope.npz")


def test_damaged_file_names_the_file(tmp_path):
    path = policy.save(tmp_path / "p.npz", random_params(SMALL_LAYERS), SMALL_LAYERS)
    path.write_bytes(path.read_bytes()[:200])
    with pytest.raises(PolicyError, match=r"p\.npz"):
        policy.load(path)
    (tmp_path / "text.npz").write_text("not a zip")
    with pytest.raises(PolicyError, match=r"text\.npz: cannot read"):
        policy.load(tmp_path / "text.npz")
    assert issubclass(PolicyError, ValueError)


def test_missing_key_is_named(tmp_path):
    path = tmp_path / "partial.npz"
    np.savez(path, params=random_params(SMALL_LAYERS), layers=np.array(SMALL_LAYERS))
    with pytest.raises(PolicyError, match=r"partial\.npz: missing activation, obs_version"):
        policy.load(path)


def test_params_that_do_not_fit_the_layers(tmp_path):
    path = tmp_path / "bad.npz"
    np.savez(path, params=np.zeros(10, np.float32), layers=np.array(SMALL_LAYERS), activation=np.str_("tanh"),
             obs_version=np.int64(1))
    with pytest.raises(PolicyError, match=r"bad\.npz: 10 parameters do not fit layers 102-64-3"):
        policy.load(path)
    with pytest.raises(PolicyError, match="unknown activation"):
        Policy(random_params(SMALL_LAYERS), SMALL_LAYERS, "sigmoid")
    with pytest.raises(PolicyError, match="NaN"):
        Policy(np.full(policy.n_params(SMALL_LAYERS), np.nan), SMALL_LAYERS)


def test_mismatched_policy_names_both_shapes(tmp_path):
    path = policy.save(tmp_path / "x.npz", random_params(SMALL_LAYERS), SMALL_LAYERS)
    sim = Simulator(NEURAL_SMALL)
    with pytest.raises(PolicyError) as info:
        sim.run(policies={"blue": policy.load(path)})
    message = str(info.value)
    assert "x.npz" in message and "102-64-3" in message
    assert "mission policy 'shared' needs 102-200-200-50-3" in message


def test_mismatched_vector_and_activation():
    sim = Simulator(NEURAL_SMALL)
    with pytest.raises(PolicyError, match=r"'shared' \(102-200-200-50-3\) needs 71003"):
        sim.run(policies={"shared": np.zeros(5, np.float32)})
    relu = Policy(np.zeros(71_003, np.float32), policy.DEFAULT_LAYERS, "relu")
    with pytest.raises(PolicyError, match="relu but mission policy 'shared' needs 102-200-200-50-3 tanh"):
        sim.run(policies={"red": relu})
    old = Policy(np.zeros(71_003, np.float32), policy.DEFAULT_LAYERS, obs_version=2)
    with pytest.raises(PolicyError, match="observation version 2"):
        sim.run(policies={"red": old})


def test_keys_are_teams_or_policies(tmp_path):
    sim = Simulator(NEURAL_SMALL)
    zeros = np.zeros(71_003, np.float32)
    by_team = sim.run(seed=1, policies={"red": zeros})
    by_name = sim.run(seed=1, policies={"shared": zeros})
    by_path = sim.run(seed=1, policies={"blue": policy.save(tmp_path / "z.npz", zeros)})
    assert by_team.teams == by_name.teams == by_path.teams
    with pytest.raises(PolicyError, match="no policy or neural team 'green'"):
        sim.run(policies={"green": zeros})
    with pytest.raises(PolicyError, match="both set policy 'shared'"):
        sim.run(policies={"blue": zeros, "red": zeros})
