"""The scripted behaviours of issue #20, each against what its guidance law promises: `follow` holds
its slot off a leader, `patrol` settles on its orbit or flies its loop, `retreat` sends damaged agents
home."""

import numpy as np
import pytest

import swarm_evolve
from tests.combat.combat_helpers import entity, mission


def aircraft(team, x, y, z, autonomy, **extra):
    return entity(team, x, y, z, motion="simple_aircraft", speed=25, min_spacing=0, autonomy=autonomy, **extra)


def flown(write_mission, entities, duration):
    return swarm_evolve.Simulator(write_mission(mission(entities, duration=duration))).run(record=True).replay


@pytest.mark.parametrize("start_y", [150.0, -200.0])
def test_follow_holds_slots_line_abreast_behind_the_leader(write_mission, start_y):
    leader = aircraft("blue", 0, 0, 100, {"plugin": "straight", "speed": 22})
    followers = aircraft("blue", -300, start_y, 160, {"plugin": "follow", "leader_group": 0, "offset_ahead": -60,
                                                      "offset_up": 10, "spacing": 25},
                         count=3, spawn={"x": [-300, -250], "y": [start_y, start_y + 40], "z": [150, 170]})
    replay = flown(write_mission, [leader, followers], duration=120)
    pos = replay["pos"]
    for frame in (-1, -50):  # settled: the last frame and 5 s before
        lead = pos[frame, 0]
        for k in range(3):
            slot = lead + np.array([-60.0, (k - 1) * 25.0, 10.0])
            assert np.linalg.norm(pos[frame, 1 + k] - slot) < 8.0, (k, pos[frame, 1 + k], slot)
    assert replay["alive"][-1].all()


def test_follow_centroid_of_a_group(write_mission):
    pair = aircraft("blue", 0, 0, 100, {"plugin": "straight", "speed": 22}, count=2,
                    spawn={"x": [0, 0], "y": [-40, 40], "z": [100, 100]})
    follower = aircraft("blue", -200, 100, 100, {"plugin": "follow", "leader": "centroid", "leader_group": 0,
                                                  "offset_ahead": -50})
    pos = flown(write_mission, [pair, follower], duration=120)["pos"]
    centroid = pos[-1, :2].mean(axis=0)
    assert np.linalg.norm(pos[-1, 2] - (centroid + [-50.0, 0.0, 0.0])) < 8.0


def fixed_wing(team, x, y, z, autonomy):
    return entity(team, x, y, z, motion="fixed_wing_6dof", controller={"plugin": "fixed_wing_pid"}, speed=25,
                  min_spacing=0, autonomy=autonomy)


def test_patrol_orbit_settles_on_the_circle_counter_clockwise(write_mission):
    guard = fixed_wing("blue", 600, 0, 100, {"plugin": "patrol", "mode": "orbit", "centre": "point", "centre_x": 100,
                                           "centre_y": -50, "radius": 250, "altitude": 120})
    pos = flown(write_mission, [guard], duration=150)["pos"][:, 0]
    rel = pos[-300:, :2] - [100.0, -50.0]  # the last 30 s
    radius = np.linalg.norm(rel, axis=1)
    assert np.all(np.abs(radius - 250.0) < 5.0)
    assert np.all(np.abs(pos[-300:, 2] - 120.0) < 5.0)
    turn = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    assert np.all(np.diff(turn) > 0)  # counter-clockwise seen from above


def test_patrol_orbit_clockwise(write_mission):
    guard = fixed_wing("blue", 0, 0, 100, {"plugin": "patrol", "mode": "orbit", "centre": "own_base", "radius": 300,
                                           "direction": "cw"})
    pos = flown(write_mission, [guard], duration=150)["pos"][-300:, 0, :2]  # own (blue) base at the origin
    assert np.all(np.abs(np.linalg.norm(pos, axis=1) - 300.0) < 5.0)
    assert np.all(np.diff(np.unwrap(np.arctan2(pos[:, 1], pos[:, 0]))) < 0)


def test_patrol_orbit_with_a_lagging_course_loop_settles_just_outside(write_mission):
    # simple_aircraft's first-order course response lags the field: B&M's missing roll feed-forward.
    guard = aircraft("blue", 0, 0, 100, {"plugin": "patrol", "mode": "orbit", "centre": "own_base", "radius": 300})
    radius = np.linalg.norm(flown(write_mission, [guard], duration=150)["pos"][-300:, 0, :2], axis=1)
    assert np.all((radius > 300.0) & (radius < 320.0))


def test_patrol_loop_visits_every_corner_in_order(write_mission):
    square = [[400, 0, 100], [400, 400, 100], [0, 400, 100], [0, 0, 100]]
    guard = aircraft("blue", -100, -100, 100, {"plugin": "patrol", "mode": "loop", "points": square})
    pos = flown(write_mission, [guard], duration=260)["pos"][:, 0]
    # Each corner is passed close by, in the loop's order, and more than once in 260 s (a lap is ~70 s).
    passes = []
    for t, p in enumerate(pos):
        near = [k for k, c in enumerate(square) if np.linalg.norm(p[:2] - np.array(c[:2])) < 40.0]
        if near and (not passes or passes[-1] != near[0]):
            passes.append(near[0])
    assert len(passes) >= 8
    assert all((b - a) % 4 == 1 for a, b in zip(passes, passes[1:]))


@pytest.mark.parametrize("health_below, goes_home", [(2.0, True), (0.5, False)])
def test_retreat_sends_damaged_agents_home(write_mission, health_below, goes_home):
    # The gun gives its carrier 1 hit point: below 2 counts as damaged, below 0.5 does not.
    agent = aircraft("blue", 0, 0, 100, {"plugin": "straight"}, weapon={"plugin": "gun"},
                     safety={"plugin": "retreat", "health_below": health_below, "altitude": 80})
    tree = mission([agent], duration=40, blue_base=(-2000, 0, 0))
    pos = swarm_evolve.Simulator(write_mission(tree)).run(record=True).replay["pos"][:, 0]
    if goes_home:
        assert pos[-1, 0] < -500 and abs(pos[-1, 2] - 80) < 5
    else:
        assert pos[-1, 0] > 500 and abs(pos[-1, 2] - 100) < 5
