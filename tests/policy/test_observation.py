"""The 102 observations (docs/observations.md, obs_version 1) against hand-computed values."""

import math

import numpy as np
import pytest

from swarm_evolve import _core
from swarm_evolve.sim import Simulator
from tests.policy.conftest import observe, NEURAL_SMALL, THREE_AGENTS, mission_tree, reference_observation


def test_layout_constants():
    assert _core.OBS_SIZE == 102
    assert _core.OBS_VERSION == 1


def test_hand_computed_observation_of_agent_a():
    obs = observe(Simulator(THREE_AGENTS), 11)
    assert obs.shape == (102, 3) and obs.dtype == np.float32
    # A at (0, 0, 100) heading north (yaw 90°): the heading frame maps world (x, y, z) to (y, -x, z).
    expected = np.zeros(102)
    expected[0:9] = [0, 0, 1.0, 0, 0, 0.5, 2.0, 0, 0]  # velocity (0, 20, 0) is 20 m/s straight ahead
    # Home base (-400, 0, 0): relative (-400, 0, -100) -> (0, 400, -100), i.e. 400 m to the left.
    expected[9:13] = [0, 0.4, -0.1, math.sqrt(400**2 + 100**2) / 1000]
    # Enemy base (300, 0, 0): relative (300, 0, -100) -> (0, -300, -100), to the right.
    expected[13:17] = [0, -0.3, -0.1, math.sqrt(300**2 + 100**2) / 1000]
    # Ally B at (30, 40, 110) heading east at 25 m/s: relative (30, 40, 10) -> (40, -30, 10); its yaw is
    # 90° right of A's; its velocity (25, 0, 0) -> (0, -25, 0).
    expected[17:27] = [0.4, -0.3, 0.1, math.sqrt(2600) / 100, 0, 0, -0.5, 0, -2.5, 0]
    # Enemy C at (100, -50, 90) heading west at 30 m/s: relative (100, -50, -10) -> (-50, -100, -10);
    # relative velocity (-30, 0, 0) - (0, 20, 0) = (-30, -20, 0) -> (-20, 30, 0).
    expected[67:74] = [-0.5, -1.0, -0.1, math.sqrt(12600) / 100, -2.0, 3.0, 0]
    np.testing.assert_allclose(obs[:, 0], expected, atol=1e-6)


def test_every_agent_matches_the_reference():
    obs = observe(Simulator(THREE_AGENTS), 11)
    pos = np.array([[0, 0, 100], [30, 40, 110], [100, -50, 90]], float)
    vel = np.array([[0, 20, 0], [25, 0, 0], [-30, 0, 0]], float)
    att = np.array([[0, 0, np.pi / 2], [0, 0, 0], [0, 0, np.pi]], float)
    bases = [np.array([-400.0, 0, 0]), np.array([300.0, 0, 0])]
    for i in range(3):
        ref = reference_observation(i, pos, vel, att, [0, 0, 1], bases)
        np.testing.assert_allclose(obs[:, i], ref, atol=1e-5, err_msg=f"agent {i}")
    # C sees no ally; its enemy slots hold A and B nearest first (A at 112 m, B at 114 m).
    assert not obs[17:67, 2].any()
    assert obs[70, 2] < obs[77, 2]


def test_sensor_range_hides_far_neighbours(write_tree):
    tree = mission_tree(THREE_AGENTS)
    tree["entities"][0]["autonomy"]["sensor_range"] = 60.0  # A sees B (51 m) but not C (112 m)
    obs = observe(Simulator(write_tree(tree)), 11)
    assert obs[20, 0] == pytest.approx(math.sqrt(2600) / 100, rel=1e-6)
    assert not obs[67:, 0].any()
    assert obs[67:74, 1].any()  # B's group keeps the unlimited default


def test_observations_match_reference_in_a_crowd():
    sim = Simulator(NEURAL_SMALL)
    obs = observe(sim, 3)
    replay = sim.run(seed=3, record=True).replay  # frame 0 is the state right after reset
    pos, vel, att = (np.asarray(replay[k])[0] for k in ("pos", "vel", "att"))
    team = np.asarray(sim.model.agent_team)
    bases = [np.array(t.base, float) for t in sim.mission.teams]
    for i in range(len(team)):
        np.testing.assert_allclose(obs[:, i], reference_observation(i, pos, vel, att, team, bases),
                                   atol=2e-5, err_msg=f"agent {i}")
    # 10 blue: every blue agent has 5 allies and 4 enemies; the fifth enemy slot is empty.
    assert np.all(obs[17 + 40 + 3, :10] > 0)  # fifth ally's distance
    assert np.all(obs[67 + 21 + 3, :10] > 0)  # fourth enemy's distance
    assert not obs[67 + 28 :, :10].any()


def test_agents_without_a_policy_have_no_observation(write_tree):
    tree = mission_tree(THREE_AGENTS)
    tree["entities"][2]["autonomy"] = {"plugin": "straight"}
    tree["entities"][2].pop("policy")
    obs = observe(Simulator(write_tree(tree)), 11)
    assert not obs[:, 2].any()
    assert obs[67:71, 0].any()  # C is still sensed as A's enemy
