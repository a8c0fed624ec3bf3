"""The `avoidance` safety plugin (docs/weapons.md): ground first, then the nearest agent within 10 m."""

import math

import numpy as np

import swarm_evolve
from tests.combat.combat_helpers import entity, mission
from tests.conftest import one_agent_mission

AVOID = {"plugin": "avoidance"}


def run(write_mission, tree, seed=None):
    return swarm_evolve.Simulator(write_mission(tree)).run(seed=seed, record=True)


def converging(safety, interaction="midair_sphere", angle=10.0, lateral=30.0, speed=25.0):
    """Red crosses blue's track from the north at `angle` degrees, timed so both reach the crossing
    together: a collision course for two `straight` aircraft at the same altitude."""
    t = lateral / (speed * math.sin(math.radians(angle)))
    x0 = speed * t * (1.0 - math.cos(math.radians(angle)))
    extra = {"safety": AVOID} if safety else {}
    blue = entity("blue", 0, 0, 100, motion="simple_aircraft", speed=speed, **extra)
    red = entity("red", x0, lateral, 100, motion="simple_aircraft", heading=-angle, speed=speed, **extra)
    return mission([blue, red], duration=8, interactions=[interaction])


def test_avoidance_prevents_a_scripted_collision(write_mission):
    for interaction in ("midair_sphere", "midair_fcl"):
        without = run(write_mission, converging(False, interaction))
        assert without.teams["blue"].midair_collisions == 1
        with_it = run(write_mission, converging(True, interaction))
        assert with_it.teams["blue"].midair_collisions == 0 and with_it.teams["blue"].survivors == 1
        gap = np.linalg.norm(with_it.replay["pos"][:, 0] - with_it.replay["pos"][:, 1], axis=1)
        assert gap.min() > 5.0


def test_steers_directly_away_from_the_nearest(write_mission):
    # Blue at the origin heading +x, red hovering 8 m to its north-east: blue turns to head south-west.
    blue = entity("blue", 0, 0, 100, motion="simple_aircraft", speed=25, safety=AVOID)
    red = entity("red", 6, 5.3, 100, min_spacing=0)
    far_ally = entity("blue", 0, -9.5, 100, min_spacing=0)  # within 10 m too, but farther than red
    replay = run(write_mission, mission([blue, red, far_ally], duration=0.3)).replay
    # After one step the roll command has gone negative (right turn, towards -y): away from red at +y.
    assert replay["att"][1, 0, 0] < 0.0
    quiet = run(write_mission, mission([entity("blue", 0, 0, 100, motion="simple_aircraft", speed=25, safety=AVOID),
                                        entity("red", 0, 40, 100)], duration=0.3)).replay
    assert quiet["att"][1, 0, 0] == 0.0  # nobody within 10 m: the autonomy's command stands


def test_ground_rule_climbs_out_of_a_dive(write_mission):
    tree = one_agent_mission(autonomy={"plugin": "waypoints", "points": [[5000, 0, -50]]})
    tree["interactions"] = [{"plugin": "ground_collision"}]
    tree["run"]["duration"] = 120
    assert run(write_mission, tree).teams["blue"].ground_collisions == 1
    tree["entities"][0]["safety"] = AVOID
    result = run(write_mission, tree)
    assert result.teams["blue"].ground_collisions == 0 and result.teams["blue"].survivors == 1
    z = result.replay["pos"][:, 0, 2]
    assert z.min() > 1.5 and z[-100:].min() > 4.0  # it levels off near the 10 m floor


def test_firing_is_not_affected(write_mission):
    # A defender with an ally 6 m away keeps shooting while the safety layer steers it.
    gunner = entity("blue", 0, 0, 100, min_spacing=0, safety=AVOID,
                    autonomy={"plugin": "defender", "station_radius": 0, "station_altitude": 100,
                              "station_altitude_spread": 0, "pursue": False},
                    controller={"plugin": "simple_quadrotor_lqr", "yaw_gain": 0}, weapon={"plugin": "gun"})
    ally = entity("blue", -3, -5, 100, min_spacing=0)
    target = entity("red", 50, 0, 100, min_spacing=0, weapon={"plugin": "gun", "hit_points": 1e9})
    result = run(write_mission, mission([gunner, ally, target], duration=2))
    assert result.teams["blue"].shots == 4
