"""The opt-in bf16 policy (issue #21): against a numpy model of its rounding, against fp32, independent of
the batch in each kernel, the same bits run alone or in a rollout, and fp32 with a warning where the CPU
has neither AMX nor AVX-512 BF16."""

import warnings

import numpy as np
import pytest

from swarm_evolve import MissionError, _core, policy
from swarm_evolve.sim import Simulator
from tests.conftest import MISSIONS
from tests.policy.conftest import NEURAL_SMALL, mission_tree, numpy_mlp, observe

SMALL = MISSIONS / "base_attack_small.yaml"
AVAILABLE = _core._testing.bf16_kernel()
# The bf16 kernels this machine can run: AMX machines run both (AVX-512 BF16 by capping the choice).
KERNELS = {"amx_bf16": ["amx_bf16", "avx512_bf16"], "avx512_bf16": ["avx512_bf16"]}.get(AVAILABLE, [])
needs_bf16 = pytest.mark.skipif(not KERNELS, reason="this CPU has neither AMX nor AVX-512 BF16")


@pytest.fixture
def kernel_cap():
    """Compiles models with the bf16 kernel capped at the given one; lifts the cap afterwards."""
    yield _core._testing.set_bf16_kernel_cap
    _core._testing.set_bf16_kernel_cap("none")


def bf16(a) -> np.ndarray:
    """fp32 -> bf16 (kept as float32), round to nearest even: VCVTNEPS2BF16 on normal numbers."""
    u = np.ascontiguousarray(a, dtype=np.float32).view(np.uint32).astype(np.uint64)
    u = ((u + 0x7FFF + ((u >> 16) & 1)) & 0xFFFF0000).astype(np.uint32)
    return u.view(np.float32)


def numpy_bf16_mlp(params, layers, obs, activation="tanh"):
    """The bf16 path in float64: weights and every layer's inputs rounded to bf16, biases kept in fp32."""
    x = bf16(obs).astype(np.float64)
    offset = 0
    for i, (n_in, n_out) in enumerate(zip(layers[:-1], layers[1:])):
        w = bf16(params[offset : offset + n_out * n_in]).astype(np.float64).reshape(n_out, n_in)
        offset += n_out * n_in
        b = params[offset : offset + n_out].astype(np.float64)
        offset += n_out
        x = {"tanh": np.tanh, "relu": lambda v: np.maximum(v, 0.0), "linear": lambda v: v}[activation](w @ x + b[:, None])
        if i < len(layers) - 2:
            x = bf16(x.astype(np.float32)).astype(np.float64)
    return x


def bf16_sim(path=NEURAL_SMALL, overrides=()):
    return Simulator(path, ["policies.0.precision=bf16", *overrides])


def kernel_of(sim, name):
    return next(p["kernel"] for p in sim.model.policies if p["name"] == name)


def test_precision_defaults_to_fp32_and_is_checked(write_tree):
    sim = Simulator(NEURAL_SMALL)
    assert [p["precision"] for p in sim.model.policies] == ["fp32"]
    assert kernel_of(sim, "shared") == "fp32"
    tree = mission_tree(NEURAL_SMALL)
    tree["policies"][0]["precision"] = "fp16"
    with pytest.raises(MissionError, match="precision"):
        Simulator(write_tree(tree))


@needs_bf16
@pytest.mark.parametrize("kernel", KERNELS)
def test_bf16_matches_a_numpy_model_of_its_rounding(kernel, kernel_cap):
    kernel_cap(kernel)
    sim = bf16_sim()
    assert kernel_of(sim, "shared") == kernel
    rng = np.random.default_rng(0)
    params = rng.normal(0, 0.3, 71_003).astype(np.float32)
    for x in (observe(sim, 4), rng.normal(0, 2, (102, 37)).astype(np.float32)):
        out = sim.model.policy_forward("shared", params, x)
        ref = numpy_bf16_mlp(params, policy.DEFAULT_LAYERS, x)
        fp32 = numpy_mlp(params, policy.DEFAULT_LAYERS, x)
        # Left: fp32 sums against float64 (about 1e-7 here), and the rare hidden value on a bf16 rounding
        # boundary that fp32 and float64 round apart; bf16 itself is about 0.04 from fp32.
        np.testing.assert_allclose(out, ref, atol=1e-3, rtol=0)
        assert np.median(np.abs(out - ref)) < 1e-6
        assert np.abs(out - fp32).max() > 10 * np.abs(out - ref).max()


@needs_bf16
@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("activation", ["relu", "linear"])
def test_other_activations_and_odd_sizes(kernel, activation, kernel_cap, write_tree):
    kernel_cap(kernel)
    tree = mission_tree(NEURAL_SMALL)
    layers = [102, 33, 17, 3]  # inputs not a whole number of 32-wide chunks, outputs not of 16-row panels
    tree["policies"].append({"name": "small", "layers": layers, "activation": activation, "precision": "bf16"})
    tree["entities"].append({**tree["entities"][0], "count": 1, "policy": "small"})  # a block no entity runs is an error
    sim = Simulator(write_tree(tree))
    rng = np.random.default_rng(1)
    params = rng.normal(0, 0.2, policy.n_params(layers)).astype(np.float32)
    x = rng.normal(0, 1, (102, 9)).astype(np.float32)
    np.testing.assert_allclose(sim.model.policy_forward("small", params, x),
                               numpy_bf16_mlp(params, layers, x, activation), atol=2e-3, rtol=0)


@needs_bf16
@pytest.mark.parametrize("kernel", KERNELS)
def test_bf16_columns_do_not_depend_on_the_batch(kernel, kernel_cap):
    # Every batch size from one column to several AMX row tiles and register tiles, every position.
    kernel_cap(kernel)
    sim = bf16_sim()
    rng = np.random.default_rng(2)
    params = rng.normal(0, 0.3, 71_003).astype(np.float32)
    x = rng.normal(0, 1, (102, 70)).astype(np.float32)
    full = sim.model.policy_forward("shared", params, x)
    for n in (1, 2, 7, 8, 9, 15, 16, 17, 31, 32, 33, 47, 69):
        start = (n * 7) % (70 - n + 1)
        np.testing.assert_array_equal(sim.model.policy_forward("shared", params, x[:, start : start + n]),
                                      full[:, start : start + n])
    order = rng.permutation(70)
    np.testing.assert_array_equal(sim.model.policy_forward("shared", params, x[:, order]), full[:, order])


@needs_bf16
@pytest.mark.parametrize("kernel", KERNELS)
def test_bf16_rollout_equals_runs_alone(kernel, kernel_cap):
    kernel_cap(kernel)
    sim = bf16_sim(SMALL, ["run.duration=20"])
    rng = np.random.default_rng(3)
    shared = {"attack": (sim.initial_params("attack") + rng.normal(0, 0.05, 71_003)).astype(np.float32)}
    seeds = [21, 22, 23, 24, 25]
    results = sim.rollout([shared] * 5, seeds, record=True)
    for seed, result in zip(seeds, results):
        alone = sim.run(seed=seed, policies=shared, record=True)
        assert result.teams == alone.teams and result.steps == alone.steps
        np.testing.assert_array_equal(result.replay["pos"], alone.replay["pos"])
    again = bf16_sim(SMALL, ["run.duration=20"]).run(seed=21, policies=shared, record=True)
    np.testing.assert_array_equal(again.replay["pos"], results[0].replay["pos"])


@needs_bf16
def test_bf16_episodes_differ_from_fp32():
    # The setting reaches the policy stage: the same episode flies differently.
    fp32 = Simulator(SMALL, ["run.duration=20"]).run(seed=3, record=True)
    b = bf16_sim(SMALL, ["run.duration=20"]).run(seed=3, record=True)
    assert not np.array_equal(fp32.replay["pos"], b.replay["pos"])


def test_without_bf16_units_it_runs_fp32_with_a_warning(kernel_cap):
    kernel_cap("fp32")  # what a machine with neither AMX nor AVX-512 BF16 detects
    with pytest.warns(RuntimeWarning, match="neither AMX nor AVX-512 BF16"):
        sim = bf16_sim()
    assert kernel_of(sim, "shared") == "fp32"
    assert [p["precision"] for p in sim.model.policies] == ["fp32"]
    rng = np.random.default_rng(4)
    params = rng.normal(0, 0.3, 71_003).astype(np.float32)
    x = rng.normal(0, 1, (102, 11)).astype(np.float32)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        plain = Simulator(NEURAL_SMALL)
    np.testing.assert_array_equal(sim.model.policy_forward("shared", params, x),
                                  plain.model.policy_forward("shared", params, x))


def test_peak_microkernels_report_positive_rates():
    assert _core._testing.peak_gflops("fp32", 0.01) > 0
    for kernel in KERNELS:
        assert _core._testing.peak_gflops(kernel, 0.01) > 0
