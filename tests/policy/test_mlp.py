"""The engine's MLP (docs/observations.md, The network) against a numpy reference; shapes, parameter counts and initialization."""

import numpy as np
import pytest

from swarm_evolve import MissionError, _core, policy
from swarm_evolve.sim import Simulator
from tests.policy.conftest import observe, NEURAL_SMALL, THREE_AGENTS, mission_tree, numpy_mlp


def test_default_shape_has_71003_parameters():
    assert policy.n_params(policy.DEFAULT_LAYERS) == 71_003
    info = Simulator(NEURAL_SMALL).policies["shared"]
    assert info.layers == (102, 200, 200, 50, 3) and info.n_params == 71_003
    assert info.teams == ("blue", "red") and info.n_agents == 14


def test_entities_without_a_policy_share_the_implicit_default(write_tree):
    tree = mission_tree(NEURAL_SMALL)
    del tree["policies"]
    for entity in tree["entities"]:
        entity.pop("policy")
    info = Simulator(write_tree(tree)).policies["default"]
    assert info.layers == policy.DEFAULT_LAYERS and info.activation == "tanh" and info.n_params == 71_003
    assert info.teams == ("blue", "red")


def test_tanh_is_within_its_stated_bound():
    """The policy stage's tanh (engine/dense_math.h: a rational function, clamped at |x| = 9) is within 6 ulp
    of float64 tanh over its whole range, with FMA or without (a portable build), odd, and passes NaN and
    the infinities."""
    rng = np.random.default_rng(3)
    x = np.concatenate([np.linspace(0, 12, 2_000_001), 10 ** rng.uniform(-30, 1, 500_000)]).astype(np.float32)
    got = _core._testing.dense_tanh(x).astype(np.float64)
    want = np.tanh(x.astype(np.float64))
    ulps = np.abs(got - want) / np.spacing(want.astype(np.float32)).astype(np.float64)
    assert ulps.max() <= 6
    assert np.array_equal(_core._testing.dense_tanh(-x), -_core._testing.dense_tanh(x))
    special = _core._testing.dense_tanh(np.array([np.nan, np.inf, -np.inf, 0.0], np.float32))
    assert np.isnan(special[0]) and abs(special[1] - 1.0) <= 6 * 2**-24 and special[2] == -special[1]
    assert special[3] == 0.0


@pytest.mark.parametrize("layers", [[102, 8, 3], [102, 24, 3], [102, 200, 200, 50, 3]])
def test_a_column_gives_the_same_bits_whatever_the_columns_beside_it(write_tree, layers):
    """Every tile shape (one to a dozen columns, one or more panels) sums each output alike: a column's
    outputs do not depend on how many columns share the product."""
    tree = mission_tree(NEURAL_SMALL)
    tree["policies"] = [{**tree["policies"][0], "layers": layers}]
    sim = Simulator(write_tree(tree))
    name = next(iter(sim.policies))
    rng = np.random.default_rng(6)
    params = rng.normal(0, 0.5, policy.n_params(layers)).astype(np.float32)
    x = rng.normal(0, 1, (102, 30)).astype(np.float32)
    alone = np.concatenate([sim.model.policy_forward(name, params, x[:, j : j + 1]) for j in range(30)], axis=1)
    for n in range(2, 31):
        assert np.array_equal(sim.model.policy_forward(name, params, x[:, :n]), alone[:, :n]), n


def test_mlp_matches_numpy():
    sim = Simulator(NEURAL_SMALL)
    rng = np.random.default_rng(0)
    params = rng.normal(0, 0.3, 71_003).astype(np.float32)
    obs = observe(sim, 4)  # real observations, then random ones covering the tanh range
    for x in (obs, rng.normal(0, 2, (102, 37)).astype(np.float32)):
        out = sim.model.policy_forward("shared", params, x)
        ref = numpy_mlp(params, policy.DEFAULT_LAYERS, x)
        assert out.shape == (3, x.shape[1]) and out.dtype == np.float32
        np.testing.assert_allclose(out, ref, atol=1e-5, rtol=0)


@pytest.mark.parametrize("activation", ["relu", "linear"])
def test_other_activations_match_numpy(write_tree, activation):
    tree = mission_tree(NEURAL_SMALL)
    tree["policies"].append({"name": "small", "layers": [102, 16, 8, 3], "activation": activation})
    tree["entities"].append({**tree["entities"][0], "count": 1, "policy": "small"})  # a block no entity runs is an error
    sim = Simulator(write_tree(tree))
    rng = np.random.default_rng(1)
    params = rng.normal(0, 0.2, policy.n_params([102, 16, 8, 3])).astype(np.float32)
    x = rng.normal(0, 1, (102, 9)).astype(np.float32)
    np.testing.assert_allclose(sim.model.policy_forward("small", params, x),
                               numpy_mlp(params, [102, 16, 8, 3], x, activation), atol=1e-5, rtol=0)


def test_initialization_is_lecun_uniform_from_the_mission_seed():
    sim = Simulator(NEURAL_SMALL)
    params = sim.initial_params("shared")
    assert params.dtype == np.float32 and params.shape == (71_003,)
    offset = 0
    for n_in, n_out in zip(policy.DEFAULT_LAYERS[:-1], policy.DEFAULT_LAYERS[1:]):
        block = params[offset : offset + n_out * n_in + n_out]  # weights and biases share the bound
        offset += block.size
        bound = 1 / np.sqrt(n_in)
        assert np.abs(block).max() <= bound
        assert np.abs(block).max() > 0.9 * bound
        assert abs(block.mean()) < 0.2 * bound
    np.testing.assert_array_equal(params, Simulator(NEURAL_SMALL).initial_params("shared"))
    reseeded = Simulator(NEURAL_SMALL, ["run.seed=8"]).initial_params("shared")
    assert not np.array_equal(params, reseeded)


def test_runs_without_params_use_the_initial_policy():
    sim = Simulator(NEURAL_SMALL)
    a = sim.run(seed=2)
    b = sim.run(seed=2, policies={"shared": sim.initial_params("shared")})
    assert a.teams == b.teams


def test_a_policy_that_does_not_take_the_observations_is_a_mission_error(write_tree):
    tree = mission_tree(THREE_AGENTS)
    tree["policies"][0]["layers"] = [17, 8, 3]
    with pytest.raises(MissionError, match="policy 'shared' has layers 17-8-3: its input must be 102"):
        Simulator(write_tree(tree))
    tree["policies"][0]["layers"] = [102, 8, 2]
    with pytest.raises(MissionError, match="its output must be 3"):
        Simulator(write_tree(tree))
