"""Ground, base and mid-air collisions fire when, and only when, they should."""

import numpy as np
import pytest

import swarm_evolve
from tests.conftest import one_agent_mission


def run(write_mission, tree, record=True):
    return swarm_evolve.Simulator(write_mission(tree)).run(record=record)


def quad(x, y, z, team="blue", heading=0.0, **extra):
    entity = {"team": team, "count": 1, "heading_deg": heading, "speed": 0,
              "spawn": {"x": [x, x], "y": [y, y], "z": [z, z]},
              "motion": {"plugin": "simple_quadrotor"}, "autonomy": {"plugin": "straight"}}
    entity.update(extra)
    return entity


def test_ground_collision_when_descending_into_the_ground(write_mission):
    tree = one_agent_mission(autonomy={"plugin": "waypoints", "points": [[5000, 0, -50]]})
    tree["interactions"] = [{"plugin": "ground_collision"}]
    tree["run"]["duration"] = 120
    result = run(write_mission, tree)
    assert result.teams["blue"].ground_collisions == 1 and result.teams["blue"].losses == 1
    replay = result.replay
    t_hit = replay["collision_t"][0]
    assert replay["collision_kind"][0] == "ground" and replay["collision_b"][0] == -1
    frame = int(round(t_hit / 0.1))
    assert replay["pos"][frame, 0, 2] <= 1.5  # its collision sphere touched the ground
    assert replay["pos"][frame - 1, 0, 2] > 1.5  # and not one step earlier
    assert not replay["alive"][frame, 0] and replay["alive"][frame - 1, 0]


def test_no_ground_collision_in_level_flight_low_down(write_mission):
    tree = one_agent_mission(spawn={"x": [0, 0], "y": [0, 0], "z": [2, 2]})
    tree["interactions"] = [{"plugin": "ground_collision"}]
    result = run(write_mission, tree, record=False)
    assert result.teams["blue"].ground_collisions == 0 and result.teams["blue"].survivors == 1


def test_base_hit_scores_and_removes_the_attacker(write_mission):
    tree = one_agent_mission(spawn={"x": [4690, 4690], "y": [0, 0], "z": [0, 0]})
    tree["interactions"] = [{"plugin": "base_collision"}]
    tree["run"]["duration"] = 20
    result = run(write_mission, tree)
    blue = result.teams["blue"]
    assert blue.base_hits == 1 and blue.losses == 1 and blue.survivors == 0
    assert blue.score == pytest.approx(50.0)
    assert list(result.replay["base_hit_team"]) == [1]  # red's base
    # It flies 25 m/s east from 310 m short of the base centre: the 25 m sphere is reached at t = 11.4 s.
    assert result.replay["base_hit_t"][0] == pytest.approx(11.4, abs=1e-9)


def test_own_base_and_a_near_miss_do_not_count(write_mission):
    home = one_agent_mission(spawn={"x": [-5100, -5100], "y": [0, 0], "z": [10, 10]})
    home["interactions"] = [{"plugin": "base_collision"}]
    home["run"]["duration"] = 20
    assert run(write_mission, home, record=False).teams["blue"].base_hits == 0
    miss = one_agent_mission(spawn={"x": [4700, 4700], "y": [26, 26], "z": [0, 0]})
    miss["entities"][0]["spawn"]["z"] = [3, 3]
    miss["entities"][0]["spawn"]["y"] = [25.5, 25.5]
    miss["interactions"] = [{"plugin": "base_collision"}]
    miss["run"]["duration"] = 30
    assert run(write_mission, miss, record=False).teams["blue"].base_hits == 0


def test_head_on_at_40_m_s_each_cannot_tunnel(write_mission):
    # 80 m/s closing speed moves 8 m per step, far more than the 3 m the two spheres span.
    tree = one_agent_mission(speed=40, spawn={"x": [0, 0], "y": [0, 0], "z": [100, 100]})
    red = dict(tree["entities"][0], team="red", heading_deg=180, spawn={"x": [203, 203], "y": [0, 0], "z": [100, 100]})
    tree["entities"].append(red)
    for entity in tree["entities"]:
        entity["autonomy"] = {"plugin": "straight", "speed": 40}
    tree["interactions"] = [{"plugin": "midair_sphere"}]
    result = run(write_mission, tree)
    assert result.teams["blue"].midair_collisions == 1 and result.teams["red"].midair_collisions == 1
    assert result.teams["blue"].survivors == 0 and result.teams["red"].survivors == 0
    assert result.replay["collision_kind"].tolist() == ["midair"]
    # The 1.5 m spheres touch when the 203 m gap has closed to 3 m: (203 - 3) / 80 = 2.5 s.
    assert result.replay["collision_t"][0] == pytest.approx(2.5, abs=1e-9)


def test_parallel_neighbours_do_not_collide(write_mission):
    tree = {**one_agent_mission(), "entities": [quad(0, 0, 50), quad(0, 3.2, 50, team="red")]}
    tree["interactions"] = [{"plugin": "midair_sphere"}]
    result = run(write_mission, tree, record=False)
    assert result.teams["blue"].midair_collisions == 0
    closer = {**tree, "entities": [quad(0, 0, 50), quad(0, 0.9, 50, team="red", min_spacing=0)]}
    assert run(write_mission, closer, record=False).teams["blue"].midair_collisions == 1


def test_same_team_switch(write_mission):
    tree = {**one_agent_mission(), "entities": [quad(0, 0, 50), quad(0, 0.9, 50, min_spacing=0)]}
    tree["interactions"] = [{"plugin": "midair_sphere", "same_team": False}]
    assert run(write_mission, tree, record=False).teams["blue"].midair_collisions == 0
    tree["interactions"] = [{"plugin": "midair_sphere"}]
    assert run(write_mission, tree, record=False).teams["blue"].midair_collisions == 2


def test_team_eliminated_ends_the_episode(write_mission):
    tree = one_agent_mission(spawn={"x": [4690, 4690], "y": [0, 0], "z": [0, 0]})
    tree["entities"].append(quad(-3000, 0, 50, team="red"))
    tree["interactions"] = [{"plugin": "base_collision"}]
    tree["run"]["end_conditions"] = ["time_limit", "team_eliminated"]
    tree["run"]["duration"] = 60
    result = run(write_mission, tree, record=False)
    assert result.steps == 114 and result.teams["blue"].base_hits == 1
    assert np.isclose(result.sim_time, 11.4)
