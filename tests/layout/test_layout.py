"""Parameter layouts: today's single policy block bit for bit, the optimize section's copies and gains, and
what the engine runs for a member vector."""

from contextlib import nullcontext
from pathlib import Path

import numpy as np
import pytest

from swarm_evolve.evaluate import EpisodeJob, EvaluationContext, ExplicitMember, run_job
from swarm_evolve.layout import LayoutError, mission_layout, policy_layout
from swarm_evolve.mission import load_mission
from swarm_evolve.sim import Simulator

HERE = Path(__file__).parent
TRAIN_SMALL = HERE.parent / "train" / "missions" / "train_small.yaml"
TUNED = HERE / "missions" / "tuned.yaml"


@pytest.fixture(scope="module")
def tuned():
    sim = Simulator(TUNED)
    return sim, mission_layout(sim)


def test_without_an_optimize_section_the_member_is_the_policy_vector():
    sim = Simulator(TRAIN_SMALL)
    layout = policy_layout(sim, "attack")
    initial = sim.initial_params("attack")
    assert layout.names == ("attack",) and layout.size == initial.size
    assert np.array_equal(layout.initial(), initial.astype(np.float64))
    vector = np.random.default_rng(0).normal(size=layout.size)
    assert np.array_equal(layout.policies(vector)["attack"], vector.astype(np.float32))
    assert layout.gain_values(vector) == {} and layout.mission is sim.mission


@pytest.mark.parametrize("copies", ["per_group", "per_team", "per_agent"])
def test_copies_keep_the_networks_precision(copies):
    with pytest.warns(RuntimeWarning) if not _bf16_units() else nullcontext():  # fp32 where no bf16 unit
        sim = Simulator(TUNED, ["policies.0.precision=bf16", f"optimize.weights.0.copies={copies}"])
    copied = [p for p in mission_layout(sim).mission.policies if p.name.startswith("attack")]
    assert copied and {p.precision for p in copied} == {"bf16"}


def _bf16_units() -> bool:
    from swarm_evolve import _core
    return _core._testing.bf16_kernel() != "fp32"


def test_flatten_inverts_unflatten(tuned):
    _, layout = tuned
    vector = np.random.default_rng(1).normal(size=layout.size)
    blocks = layout.unflatten(vector)
    assert list(blocks) == ["attack@0", "attack@1", "gains"]
    assert [b.size for b in blocks.values()] == [851, 851, 2]
    assert np.array_equal(layout.flatten(blocks), vector)


@pytest.mark.parametrize("change, fragment", [
    (lambda b: b.pop("gains"), "missing gains"),
    (lambda b: b.update(extra=np.zeros(1)), "unknown extra"),
    (lambda b: b.update(gains=np.zeros(3)), "block 'gains' has 3 values; layout attack@0[851] + attack@1[851] + "
                                            "gains[2] needs 2"),
])
def test_blocks_that_do_not_fit_are_refused(tuned, change, fragment):
    _, layout = tuned
    blocks = dict(layout.unflatten(layout.initial()))
    change(blocks)
    with pytest.raises(LayoutError, match=fragment.replace("[", r"\[").replace("+", r"\+")):
        layout.flatten(blocks)
    with pytest.raises(LayoutError, match="does not fit layout"):
        layout.unflatten(np.zeros(layout.size + 1))


def test_copies_are_networks_of_their_own_that_start_equal(tuned):
    sim, layout = tuned
    groups = [e.policy for e in layout.mission.entities]
    assert groups == ["attack@0", "attack@1", ""]
    first, second = (b.initial for b in layout.blocks[:2])
    assert np.array_equal(first, sim.initial_params("attack")) and np.array_equal(first, second)


def test_gains_are_stored_in_units_of_their_scale_and_clipped_to_their_bounds(tuned):
    _, layout = tuned
    initial = layout.unflatten(layout.initial())["gains"]
    assert initial.tolist() == [0.25 / 0.2, 1.0 / 2.0]  # heading_kp's declared scale 0.2; altitude_gain's 2.0
    vector = layout.initial()
    vector[-2:] = [100.0, 0.75]
    values = {(t.entity, t.param): v for t, v in layout.gain_values(vector).items()}
    assert values == {(0, "heading_kp"): 1.0, (1, "heading_kp"): 1.0, (2, "altitude_gain"): 1.5}


def test_a_member_runs_its_copies_and_gains(tuned):
    """The episode of a member equals the mission written out by hand: the copies' weights as policies and
    the gains as overrides of the mission file."""
    _, layout = tuned
    rng = np.random.default_rng(2)
    vector = layout.initial()
    vector[: 2 * 851] = rng.normal(0.0, 0.5, 2 * 851)
    vector[-2:] = [2.0, 0.8]  # heading_kp 0.4, altitude_gain 1.6
    blocks = layout.unflatten(vector)
    result = run_job(EvaluationContext({"blue": layout}), EpisodeJob(0, "blue", ExplicitMember(vector), (7,)))
    by_hand = load_mission(TUNED, [f"entities.{i}.controller.heading_kp={0.2 * 2.0!r}" for i in (0, 1)]
                           + [f"entities.2.controller.altitude_gain={2.0 * 0.8!r}"])
    by_hand = mission_layout(Simulator(by_hand)).mission  # the same copies, split the same way
    episode = Simulator(by_hand).run(seed=7, policies={"attack@0": blocks["attack@0"].astype(np.float32),
                                                       "attack@1": blocks["attack@1"].astype(np.float32)})
    assert result.scores["blue"] == [episode.teams["blue"].score]
    assert result.stats[0]["red"] == {k: getattr(episode.teams["red"], k) for k in result.stats[0]["red"]}
    untuned = run_job(EvaluationContext({"blue": layout}),
                      EpisodeJob(0, "blue", ExplicitMember(np.concatenate([vector[:-2], [1.25, 0.5]])), (7,)))
    assert untuned.stats != result.stats  # the gains reach the engine


def test_equal_copies_fly_as_one_shared_network(tuned):
    # Per-group copies split one product into two; the fixed-order kernel (swarm/dense.h) makes each agent's
    # outputs independent of how many agents share its product, so equal copies fly as one network.
    _, layout = tuned
    shared = policy_layout(Simulator(TUNED), "attack")
    weights = np.random.default_rng(3).normal(0.0, 0.5, 851)
    member = np.concatenate([weights, weights, layout.unflatten(layout.initial())["gains"]])
    split = run_job(EvaluationContext({"blue": layout}), EpisodeJob(0, "blue", ExplicitMember(member), (4, 5)))
    one = run_job(EvaluationContext({"blue": shared}), EpisodeJob(0, "blue", ExplicitMember(weights), (4, 5)))
    assert split.stats == one.stats
