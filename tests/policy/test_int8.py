"""The opt-in int8 policy (issue #30 §3): weights quantised per output row, each layer's inputs per column to
7 bits, exact integer sums. Against a numpy model of that quantisation, the same bits on every int8 kernel
this CPU runs (forced one by one) and at every batch width, within a stated bound of fp32, refused
precisions, and pickled models and episodes."""

import pickle
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve import MissionError, _core, policy
from swarm_evolve.layout import mission_layout
from swarm_evolve.sim import Simulator
from tests.conftest import MISSIONS
from tests.policy.conftest import NEURAL_SMALL, mission_tree, numpy_mlp, observe

SMALL = MISSIONS / "base_attack_small.yaml"
TUNED = Path(__file__).parents[1] / "layout" / "missions" / "tuned.yaml"  # a 102-8-3 network and two gains
KERNELS = _core._testing.int8_kernels()  # int8_scalar first, then what CPUID offers (int8_avx2, ...)
ODD_LAYERS = [102, 33, 17, 3]  # inputs not whole quads of 4, outputs not whole panels of 8 or 16


@pytest.fixture
def force_kernel():
    """Compiles models with the given int8 kernel; back to the detected one afterwards."""
    yield _core._testing.set_int8_kernel
    _core._testing.set_int8_kernel("auto")


def int8_sim(path=NEURAL_SMALL, overrides=()):
    return Simulator(path, ["policies.0.precision=int8", *overrides])


def kernel_of(sim, name):
    return next(p["kernel"] for p in sim.model.policies if p["name"] == name)


def with_network(write_tree, layers, activation):
    """neural_small plus an int8 network 'small' of the given shape, run by one more agent."""
    tree = mission_tree(NEURAL_SMALL)
    tree["policies"].append({"name": "small", "layers": layers, "activation": activation, "precision": "int8"})
    tree["entities"].append({**tree["entities"][0], "count": 1, "policy": "small"})
    return Simulator(write_tree(tree))


def codes(x):
    """7-bit codes per column (swarm/dense.h) as signed integers in [-63, 63], and the columns' scales."""
    x = np.asarray(x, dtype=np.float32)
    m = np.abs(x).max(axis=0)
    inv = np.where(m > 0, np.float32(63) / np.where(m > 0, m, 1), 0).astype(np.float32)
    return np.rint(x * inv).astype(np.int64), (m / np.float32(63)).astype(np.float32)


def numpy_int8_mlp(params, layers, obs, activation="tanh"):
    """The int8 path: per-row weight scales max|W| / 127, per-column input codes, integer sums, fp64 after."""
    act = {"tanh": np.tanh, "relu": lambda v: np.maximum(v, 0.0), "linear": lambda v: v}[activation]
    x, offset = np.asarray(obs, dtype=np.float32), 0
    for n_in, n_out in zip(layers[:-1], layers[1:]):
        w = params[offset : offset + n_out * n_in].reshape(n_out, n_in)
        offset += n_out * n_in
        b = params[offset : offset + n_out].astype(np.float64)
        offset += n_out
        m = np.abs(w).max(axis=1)
        q = np.clip(np.rint(w * (np.float32(127) / m)[:, None]), -127, 127).astype(np.int64)
        u, scale = codes(x)
        x = act((q @ u) * ((m / np.float32(127)).astype(np.float64)[:, None] * scale[None, :]) + b[:, None])
        x = x.astype(np.float32)
    return x


def test_int8_is_offered_and_reported():
    assert "int8" in _core.PRECISIONS
    assert KERNELS[0] == "int8_scalar" and set(KERNELS) <= {"int8_scalar", "int8_avx2", "int8_avx_vnni",
                                                             "int8_avx512_vnni"}
    sim = int8_sim()
    assert [p["precision"] for p in sim.model.policies] == ["int8"]
    assert kernel_of(sim, "shared") == KERNELS[-1]  # the best this CPU runs


@pytest.mark.parametrize("value", ["int4", "INT8", "i8"])
def test_bad_precisions_are_refused_with_one_line_naming_the_key(value, write_tree):
    tree = mission_tree(NEURAL_SMALL)
    tree["policies"][0]["precision"] = value
    with pytest.raises(MissionError) as error:
        Simulator(write_tree(tree))
    message = str(error.value)
    assert "\n" not in message and "policies[0].precision" in message and repr(value) in message
    assert "fp32, bf16, int8" in message


def test_a_layer_too_wide_for_int32_sums_is_refused():
    with pytest.raises(MissionError, match="precision int8 and a layer of 140000 inputs: at most 133000"):
        int8_sim(overrides=["policies.0.layers=[102,140000,3]"])
    int8_sim(overrides=["policies.0.layers=[102,1000,3]"])  # 127 * 127 * 1000 is far inside int32


def test_int8_matches_a_numpy_model_of_its_quantisation():
    sim = int8_sim()
    rng = np.random.default_rng(0)
    params = rng.normal(0, 0.3, 71_003).astype(np.float32)
    for x in (observe(sim, 4), rng.normal(0, 2, (102, 37)).astype(np.float32)):
        out = sim.model.policy_forward("shared", params, x)
        ref = numpy_int8_mlp(params, policy.DEFAULT_LAYERS, x)
        fp32 = numpy_mlp(params, policy.DEFAULT_LAYERS, x)
        # Left: the fp32 epilogue and tanh against float64 (about 1e-7), and the rare hidden value on a code
        # boundary that the two round apart; int8 itself is about 0.01-0.1 from fp32 with these weights.
        np.testing.assert_allclose(out, ref, atol=0.05, rtol=0)
        assert np.median(np.abs(out - ref)) < 1e-6
        assert np.abs(out - fp32).max() > 100 * np.median(np.abs(out - ref))


def test_weights_are_scaled_per_output_row(write_tree):
    # Rows whose weights differ by 10^4 in size: each keeps its own relative precision. Inputs on the 7-bit
    # grid (integers times the column's step) are exact, so the only error is each weight's rounding, at
    # most half of its own row's step max|W_o| / 127 per unit of input.
    sim = with_network(write_tree, [102, 3], "linear")
    rng = np.random.default_rng(1)
    w = rng.uniform(-1, 1, (3, 102)) * np.array([[1e2], [1.0], [1e-2]])
    params = np.concatenate([w.ravel(), [0.5, -0.25, 0.0]]).astype(np.float32)
    grid = rng.integers(-63, 64, (102, 20)).astype(np.float32)
    grid[0] = 63  # every column's largest input: its step is exactly 1 (and 0.25 in the second half)
    x = np.concatenate([grid[:, :10], grid[:, 10:] * np.float32(0.25)], axis=1)
    out = sim.model.policy_forward("small", params, x).astype(np.float64)
    exact = w.astype(np.float32).astype(np.float64) @ x + params[-3:, None]
    step = np.abs(w.astype(np.float32)).max(axis=1) / 127
    bound = 0.5 * step[:, None] * np.abs(x).sum(axis=0)[None, :]
    assert np.all(np.abs(out - exact) <= bound * (1 + 1e-5) + 1e-6 * np.abs(exact))
    # One scale for the whole layer would put the small rows' error at the big row's step (10^4 larger).
    assert np.abs(out - exact)[2].max() < 1e-3 * step[0] * np.abs(x).sum(axis=0).max()


def test_activations_are_quantised_per_column_to_7_bits(write_tree):
    # Row o reads input o with weight 1 (an exact int8 weight: 127 at scale 1/127), so the outputs are the
    # inputs as coded: round(x * 63 / m) * m / 63 with m each column's largest |x|.
    sim = with_network(write_tree, [102, 3], "linear")
    w = np.zeros((3, 102), dtype=np.float32)
    w[0, 0] = w[1, 1] = w[2, 2] = 1.0
    params = np.concatenate([w.ravel(), np.zeros(3, dtype=np.float32)])
    rng = np.random.default_rng(2)
    x = rng.normal(0, 1, (102, 16)).astype(np.float32) * np.float32(10.0) ** rng.integers(-3, 4, 16)
    u, scale = codes(x)
    out = sim.model.policy_forward("small", params, x)
    np.testing.assert_allclose(out, u[:3] * scale.astype(np.float64), rtol=1e-6, atol=0)
    assert np.abs(u).max() == 63 and len(np.unique(u)) <= 127  # 127 levels: 7 bits
    # Each column is resolved to its own largest input: the error is at most half of its step.
    assert np.all(np.abs(out - x[:3]) <= 0.5 * scale * (1 + 1e-5))
    zeros = sim.model.policy_forward("small", params, np.zeros((102, 2), dtype=np.float32))
    np.testing.assert_array_equal(zeros, 0.0)


def test_non_finite_inputs_give_nan_outputs_as_in_fp32():
    sim = int8_sim()
    params = np.asarray(sim.initial_params("shared"), dtype=np.float32)
    x = np.random.default_rng(3).normal(0, 1, (102, 3)).astype(np.float32)
    x[5, 1] = np.nan
    x[7, 2] = np.inf
    out = sim.model.policy_forward("shared", params, x)
    assert np.isfinite(out[:, 0]).all() and np.isnan(out[:, 1:]).all()


@pytest.mark.parametrize("layers, activation", [(policy.DEFAULT_LAYERS, "tanh"), (ODD_LAYERS, "relu"),
                                                (ODD_LAYERS, "linear")])
def test_every_kernel_gives_the_same_bits(layers, activation, force_kernel, write_tree):
    # Integer sums are exact, and every kernel hands them to the same epilogue: identical outputs.
    rng = np.random.default_rng(4)
    params = rng.normal(0, 0.3, policy.n_params(layers)).astype(np.float32)
    x = rng.normal(0, 1, (102, 45)).astype(np.float32)
    outputs = {}
    for kernel in KERNELS:
        force_kernel(kernel)
        sim = with_network(write_tree, layers, activation)
        assert kernel_of(sim, "small") == kernel
        outputs[kernel] = sim.model.policy_forward("small", params, x)
    for kernel in KERNELS[1:]:
        np.testing.assert_array_equal(outputs[kernel], outputs["int8_scalar"])
    np.testing.assert_allclose(outputs["int8_scalar"], numpy_int8_mlp(params, layers, x, activation), atol=0.05)


def test_forcing_a_kernel_this_cpu_lacks_is_refused():
    for kernel in ("int8_avx2", "int8_avx_vnni", "int8_avx512_vnni"):
        if kernel not in KERNELS:
            with pytest.raises(ValueError, match="does not run on this CPU"):
                _core._testing.set_int8_kernel(kernel)
    with pytest.raises(ValueError, match="unknown int8 kernel"):
        _core._testing.set_int8_kernel("fp32")


def test_episodes_are_the_same_on_every_kernel(force_kernel):
    replays = {}
    for kernel in KERNELS:
        force_kernel(kernel)
        replays[kernel] = int8_sim(SMALL, ["run.duration=10"]).run(seed=5, record=True).replay["pos"]
    for kernel in KERNELS[1:]:
        np.testing.assert_array_equal(replays[kernel], replays["int8_scalar"])


def test_int8_columns_do_not_depend_on_the_batch():
    # Every batch size from one column to several tiles of 8, every position, any order.
    sim = int8_sim()
    rng = np.random.default_rng(5)
    params = rng.normal(0, 0.3, 71_003).astype(np.float32)
    x = rng.normal(0, 1, (102, 70)).astype(np.float32)
    full = sim.model.policy_forward("shared", params, x)
    for n in (1, 2, 3, 7, 8, 9, 15, 16, 17, 25, 33, 47, 69):
        start = (n * 7) % (70 - n + 1)
        np.testing.assert_array_equal(sim.model.policy_forward("shared", params, x[:, start : start + n]),
                                      full[:, start : start + n])
    order = rng.permutation(70)
    np.testing.assert_array_equal(sim.model.policy_forward("shared", params, x[:, order]), full[:, order])


def test_int8_rollout_equals_runs_alone():
    sim = int8_sim(SMALL, ["run.duration=20"])
    rng = np.random.default_rng(6)
    shared = {"attack": (sim.initial_params("attack") + rng.normal(0, 0.05, 71_003)).astype(np.float32)}
    seeds = [21, 22, 23, 24, 25]
    results = sim.rollout([shared] * 5, seeds, record=True)
    for seed, result in zip(seeds, results):
        alone = sim.run(seed=seed, policies=shared, record=True)
        assert result.teams == alone.teams and result.steps == alone.steps
        np.testing.assert_array_equal(result.replay["pos"], alone.replay["pos"])
    again = int8_sim(SMALL, ["run.duration=20"]).run(seed=21, policies=shared, record=True)
    np.testing.assert_array_equal(again.replay["pos"], results[0].replay["pos"])
    fp32 = Simulator(SMALL, ["run.duration=20"]).run(seed=21, policies=shared, record=True)
    assert not np.array_equal(fp32.replay["pos"], results[0].replay["pos"])  # the setting reaches the stage


def test_int8_stays_within_its_bound_of_fp32():
    # The bound docs/performance.md states: at the seeded (LeCun) initial parameters, on N(0, 1) inputs and
    # on observations, outputs in [-1, 1] within 0.02 of fp32 (measured: 0.006-0.009 at most).
    int8, fp32 = int8_sim(), Simulator(NEURAL_SMALL)
    params = np.asarray(fp32.initial_params("shared"), dtype=np.float32)
    rng = np.random.default_rng(7)
    for x in (observe(fp32, 4), rng.normal(0, 1, (102, 500)).astype(np.float32)):
        diff = np.abs(int8.model.policy_forward("shared", params, x) - fp32.model.policy_forward("shared", params, x))
        assert diff.max() < 0.02
        assert diff.max() > 0  # it is not fp32


def test_a_pickled_model_and_episode_keep_int8():
    sim = int8_sim(SMALL, ["run.duration=20"])
    model = pickle.loads(pickle.dumps(sim.model))
    assert [(p["precision"], p["kernel"]) for p in model.policies] == [("int8", KERNELS[-1])]
    params = (np.asarray(sim.initial_params("attack")) * 1.5).astype(np.float32)
    x = observe(sim, 2)
    np.testing.assert_array_equal(model.policy_forward("attack", params, x),
                                  sim.model.policy_forward("attack", params, x))
    episode = sim.episode(seed=2, policies={"attack": params})
    for _ in range(30):
        episode.step()
    copy = pickle.loads(pickle.dumps(episode._data))
    original = episode._data
    while not original.done:
        original.step_observe(), copy.step_observe()
        original.step_advance(), copy.step_advance()
        np.testing.assert_array_equal(original.policy_out, copy.policy_out)
        np.testing.assert_array_equal(original.pos, copy.pos)
    assert original.score() == copy.score()


def test_per_agent_copies_each_run_their_own_int8_network(tmp_path):
    path = tmp_path / "per_agent.yaml"
    path.write_text(TUNED.read_text().replace("copies: per_group", "copies: per_agent"))
    layout = mission_layout(Simulator(path, ["policies.0.precision=int8"]))
    sim = Simulator(layout.mission)
    assert [(p["precision"], p["kernel"], p["copies"]) for p in sim.model.policies] == [("int8", KERNELS[-1], 4)]
    copies = np.random.default_rng(8).normal(0.0, 0.5, (4, 851)).astype(np.float32)
    episode = sim.episode(seed=2, policies={"attack": copies.reshape(-1)})
    shared = Simulator(TUNED, ["policies.0.precision=int8"])  # the copies' shape, to forward each alone
    for _ in range(3):
        obs = np.array(episode.observe())
        for row in range(4):  # blue's agents, rows 0-3: copy k is the k-th agent running the network
            alone = shared.model.policy_forward("attack", copies[row], obs[row][:, None])
            assert np.array_equal(episode.policy_out[row], alone[:, 0])
        episode.advance()
