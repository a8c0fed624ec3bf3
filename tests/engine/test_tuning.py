"""A member's gains written into its episodes by the engine (issue #11 §4): each episode runs plugins rebuilt
with its values, equal to the bit to the mission with those values written in, while the compiled Model
stays as it was and episodes with different gains share a batch."""

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve.layout import GainTarget
from swarm_evolve.mission import load_mission
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"
SHORT = ["run.duration=20"]

# One gain in every slot that has tunable parameters: the blue autopilot, the blue avoidance filter and
# the red defenders' autonomy and autopilot.
GAINS = {
    (0, "controller", "heading_kp"): 2.0,
    (0, "safety", "avoid_distance"): 40.0,
    (1, "autonomy", "engage_range"): 450.0,
    (1, "controller", "max_speed"): 6.0,
}


def written_in(gains: dict) -> list[str]:
    return SHORT + [f"entities.{e}.{slot}.{param}={value!r}" for (e, slot, param), value in gains.items()]


@pytest.fixture(scope="module")
def sim():
    return swarm_evolve.Simulator(SMALL, SHORT)


def assert_same_episode(a, b):
    assert a.teams == b.teams and a.steps == b.steps
    for key in ("pos", "att", "alive"):
        np.testing.assert_array_equal(a.replay[key], b.replay[key])


def test_an_episode_with_gains_equals_the_mission_with_them_written_in(sim):
    by_hand = swarm_evolve.Simulator(load_mission(SMALL, written_in(GAINS)))
    for seed in (3, 4):
        assert_same_episode(sim.run(seed, gains=GAINS, record=True), by_hand.run(seed, record=True))
    assert sim.run(3, gains=GAINS).teams != sim.run(3).teams  # the gains reach the engine


def test_a_batch_mixing_gains_equals_each_episode_alone(sim):
    slower = {(1, "controller", "max_speed"): 3.0}
    gains = [GAINS, None, slower, GAINS, {}]
    seeds = [5, 5, 5, 6, 6]
    batch = sim.rollout([None] * len(seeds), seeds, record=True, gains=gains)
    for seed, g, result in zip(seeds, gains, batch):
        assert_same_episode(result, swarm_evolve.Simulator(load_mission(SMALL, written_in(g or {}))).run(seed, record=True))


def test_gains_leave_the_compiled_mission_as_it_was(sim):
    before = sim.run(7, record=True)
    sim.rollout([None, None], [7, 7], gains=[GAINS, GAINS])
    sim.run(7, gains=GAINS)
    assert_same_episode(sim.run(7, record=True), before)
    assert_same_episode(sim.rollout([None], [7], record=True)[0], before)


def test_an_episode_stepped_from_python_takes_gains(sim):
    episode = sim.episode(8, gains={GainTarget(0, "controller", "heading_kp"): 2.0})
    while not episode.done:
        episode.step()
    assert episode.result().teams == sim.run(8, gains={(0, "controller", "heading_kp"): 2.0}).teams


@pytest.mark.parametrize("gain, message", [
    ((0, "controller", "max_roll_deg", 30.0), r"entities\[0\]\.controller\.max_roll_deg: parameter 'max_roll_deg' "
                                             r"of fixed_wing_pid is not tunable"),
    ((0, "controller", "heading_kq", 1.0), r"entities\[0\]\.controller\.heading_kq: plugin fixed_wing_pid has no "
                                          r"parameter 'heading_kq'"),
    ((0, "controller", "heading_kp", -1.0), r"entities\[0\]\.controller\.heading_kp is -1; expected a finite "
                                           r"value in \[0, 10000\]"),
    ((0, "controller", "heading_kp", float("nan")), r"entities\[0\]\.controller\.heading_kp is nan"),
    ((1, "safety", "avoid_distance", 5.0), r"entities\[1\]\.safety\.avoid_distance: the group has no safety plugin"),
    ((2, "controller", "heading_kp", 1.0), r"entities\[2\]\.controller\.heading_kp: the mission has 2 entity groups"),
    ((0, "motion", "mass", 1.0), r"entities\[0\]\.motion\.mass: only controller, autonomy, safety and weapon"),
    ((0, "pilot", "heading_kp", 1.0), r"entities\[0\]\.pilot\.heading_kp: 'pilot' is not a plugin slot"),
])
def test_a_gain_the_engine_cannot_write_is_refused_by_name(sim, gain, message):
    *target, value = gain
    with pytest.raises(ValueError, match=message):
        sim.run(3, gains={tuple(target): value})
    with pytest.raises(ValueError, match=message):
        sim.rollout([None, None], [3, 4], gains=[{}, {tuple(target): value}])
    assert sim.run(3).teams == sim.run(3, gains={}).teams  # a refused value left nothing behind


def test_a_gain_key_that_is_not_a_target_is_refused_by_name(sim):
    with pytest.raises(ValueError, match=r"gain key \(0, 'heading_kp'\): expected a GainTarget or an \(entity, slot, "
                                         r"parameter\) triple"):
        sim.run(3, gains={(0, "heading_kp"): 1.0})
