"""Kinematic sanity of the simple models."""

import numpy as np
import pytest

import swarm_evolve
from tests.conftest import one_agent_mission


def test_straight_simple_aircraft_covers_v_times_t(write_mission):
    result = swarm_evolve.Simulator(write_mission(one_agent_mission())).run(record=True)
    pos, t = result.replay["pos"][:, 0], result.replay["t"]
    assert result.steps == 100 and t[-1] == pytest.approx(10.0)
    assert pos[-1, 0] - pos[0, 0] == pytest.approx(25.0 * 10.0, rel=1e-9)
    assert np.abs(pos[:, 1]).max() < 1e-9 and np.abs(pos[:, 2] - 100.0).max() < 1e-9
    assert np.allclose(np.linalg.norm(result.replay["vel"][:, 0], axis=1), 25.0)


def test_heading_is_respected(write_mission):
    tree = one_agent_mission(heading_deg=90)
    pos = swarm_evolve.Simulator(write_mission(tree)).run(record=True).replay["pos"][:, 0]
    assert pos[-1, 1] - pos[0, 1] == pytest.approx(250.0, rel=1e-9)
    assert abs(pos[-1, 0] - pos[0, 0]) < 1e-6


def test_waypoint_turn_reaches_the_point(write_mission):
    tree = one_agent_mission(autonomy={"plugin": "waypoints", "points": [[0, 600, 100]], "speed": 25})
    tree["run"]["duration"] = 80
    replay = swarm_evolve.Simulator(write_mission(tree)).run(record=True).replay
    distance = np.linalg.norm(replay["pos"][:, 0, :2] - [0, 600], axis=1)
    assert distance.min() < 20.0
    roll = replay["att"][:, 0, 0]
    assert np.abs(roll).max() <= np.radians(30) + 1e-12


def test_simple_quadrotor_holds_position_and_flies_to_a_point(write_mission):
    hover = one_agent_mission(motion={"plugin": "simple_quadrotor"}, speed=0)
    pos = swarm_evolve.Simulator(write_mission(hover)).run(record=True).replay["pos"][:, 0]
    assert np.abs(pos - pos[0]).max() < 1e-9
    goto = one_agent_mission(motion={"plugin": "simple_quadrotor"}, speed=0,
                             autonomy={"plugin": "waypoints", "points": [[100, 50, 120]]})
    goto["run"]["duration"] = 60
    replay = swarm_evolve.Simulator(write_mission(goto)).run(record=True).replay
    final = replay["pos"][-1, 0]
    assert np.linalg.norm(final[:2] - [100, 50]) < 10.5 and abs(final[2] - 120) < 0.5
    assert np.linalg.norm(replay["vel"][:, 0, :2], axis=1).max() <= 15.0 + 1e-9
