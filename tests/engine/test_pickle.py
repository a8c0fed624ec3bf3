"""Pickling and copying the engine (issue #28 §1): a Model as the configuration it was compiled from, a Data
as its whole state, so a copy made mid-episode continues to the same bits as the original (its agents' RNG
streams, plugin states, events and statistics included), and a Simulator as its mission and Model."""

import copy
import pickle

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve import _core
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"
GAINS = {(0, "controller", "heading_kp"): 2.0, (1, "autonomy", "engage_range"): 450.0}


@pytest.fixture(scope="module")
def sim():
    return swarm_evolve.Simulator(SMALL, ["run.duration=30"])


def state(data) -> tuple:
    """Everything of a step a user can read, as plain values."""
    return (data.time, data.steps, data.done, data.pos.copy(), data.vel.copy(), data.att.copy(),
            data.alive.copy(), data.obs.copy(), data.policy_out.copy(), list(data.events), data.score())


def assert_same(a, b):
    for x, y in zip(state(a), state(b)):
        if isinstance(x, np.ndarray):
            np.testing.assert_array_equal(x, y)
        else:
            assert x == y


def started(sim, steps: int):
    """An episode with a trained-looking policy (not its initial one) and gains, `steps` steps in."""
    params = sim.initial_params("attack") * np.float32(1.5)
    episode = sim.episode(seed=1, policies={"blue": params}, gains=GAINS)
    for _ in range(steps):
        episode.step()
    return episode._data


def continue_both(a, b, steps: int):
    """Steps both episodes on together, comparing every step."""
    for _ in range(steps):
        if a.done:
            break
        a.step_observe(), b.step_observe()
        a.step_advance(), b.step_advance()
        assert_same(a, b)
    return a


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_a_copied_episode_continues_to_the_same_bits(sim, how):
    original = started(sim, 40)
    shots_before = original.score()["red"]["shots"]
    copied = pickle.loads(pickle.dumps(original)) if how == "pickle" else copy.deepcopy(original)
    assert_same(original, copied)
    last = continue_both(original, copied, sim.model.max_steps)
    assert last.done and last.score()["red"]["shots"] > shots_before  # hit rolls drew from streams after the copy


def test_a_copy_is_independent_of_the_original(sim):
    original = started(sim, 10)
    copied = copy.deepcopy(original)
    copied.step_observe(), copied.step_advance()
    assert copied.steps == original.steps + 1
    assert not np.array_equal(copied.pos, original.pos)


def test_a_copy_equals_an_episode_run_without_copying(sim):
    # The copy's continuation is the uncopied episode's: copying changes nothing about the episode.
    copied = copy.deepcopy(started(sim, 25))
    while not copied.done:
        copied.step_observe(), copied.step_advance()
    params = sim.initial_params("attack") * np.float32(1.5)
    whole = sim.run(seed=1, policies={"blue": params}, gains=GAINS)
    assert copied.score() == {name: vars(stats) for name, stats in whole.teams.items()}


def test_a_model_pickles_as_what_it_was_compiled_from(sim):
    model = pickle.loads(pickle.dumps(sim.model))
    assert model.config == sim.model.config
    assert (model.n_agent, model.obs_size, model.team_names) == (sim.model.n_agent, sim.model.obs_size,
                                                                  sim.model.team_names)
    np.testing.assert_array_equal(model.initial_policy("attack"), sim.model.initial_policy("attack"))


def test_a_data_and_its_model_pickle_once():
    sim = swarm_evolve.Simulator(SMALL)
    a, b = _core.Data(sim.model), _core.Data(sim.model)
    copies = pickle.loads(pickle.dumps((sim.model, a, b)))
    model, a2, b2 = copies
    # Both Data copies run on the one unpickled Model (not a compiled copy each).
    assert pickle.dumps(model) == pickle.dumps(sim.model)
    a2.reset(3), b2.reset(3)
    assert a2.run(3)["teams"] == a.run(3)["teams"]


def test_a_simulator_pickles(sim):
    copied = pickle.loads(pickle.dumps(sim))
    assert copied.mission == sim.mission and copied.policies == sim.policies
    assert copied.run(seed=4).teams == sim.run(seed=4).teams
    assert [r.teams for r in copied.rollout([None, None], [4, 5])] == [r.teams for r in sim.rollout([None, None],
                                                                                                        [4, 5])]


def test_a_pickled_episode_of_another_mission_is_refused(sim):
    other = swarm_evolve.Simulator(MISSIONS / "team_match_small.yaml")
    model, gains, blob = started(sim, 3).__getstate__()
    with pytest.raises(ValueError, match="does not fit this mission"):
        _core.Data.__new__(_core.Data).__setstate__((other.model, [], blob))
    with pytest.raises(ValueError, match="another engine version"):
        _core.Data.__new__(_core.Data).__setstate__((model, gains, b"\0" * 16))


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_a_copy_carries_the_final_position_statistics(sim, how):
    """The statistics are copied as they stand (group_stats() reads them without scoring again), the final
    positions included; and the copy ends with the original's."""
    original = started(sim, 40)
    original.score()  # writes the final positions of the state now into every team's and group's statistics
    before = original.group_stats()
    assert any(stats["final_x"] != 0.0 for stats in before.values())
    copied = pickle.loads(pickle.dumps(original)) if how == "pickle" else copy.deepcopy(original)
    assert copied.group_stats() == before
    while not original.done:
        original.step_observe(), copied.step_observe()
        original.step_advance(), copied.step_advance()
    assert copied.score() == original.score() and copied.group_stats() == original.group_stats()
