"""The `gun` weapon (docs/weapons.md): who draws fire, range and cone, rate and ammunition, hit statistics."""

import math

import numpy as np
import pytest

import swarm_evolve
from tests.combat.combat_helpers import entity, mission, p_hit, shooter, within_binomial

TOUGH = {"plugin": "gun", "hit_points": 1e9}  # a target that survives every hit, so shots keep coming


def run(write_mission, tree, seed=None):
    return swarm_evolve.Simulator(write_mission(tree)).run(seed=seed, record=True)


def target(x, y, z, **extra):
    return entity("red", x, y, z, weapon=TOUGH, min_spacing=0, **extra)


def test_enemy_dead_ahead_at_50_m_draws_fire(write_mission):
    result = run(write_mission, mission([shooter(), target(50, 0, 100)], duration=3))
    replay = result.replay
    assert result.teams["blue"].shots >= 5
    assert set(replay["shot_shooter"]) == {0} and set(replay["shot_target"]) == {1}
    assert replay["shot_t"][0] == pytest.approx(0.1)  # ready at once: the first step fires


def test_no_fire_without_an_enemy_in_engage_range(write_mission):
    # The defender only requests fire while an enemy is within engage_range (300 m default).
    result = run(write_mission, mission([shooter(), target(400, 0, 100)], duration=3))
    assert result.teams["blue"].shots == 0


@pytest.mark.parametrize("x, y, z, fires", [
    (99.0, 0, 100, True), (101.0, 0, 100, False),  # range R = 100 m
    (50 * math.cos(math.radians(7.0)), 50 * math.sin(math.radians(7.0)), 100, True),  # inside the 7.5 deg cone
    (50 * math.cos(math.radians(8.0)), 50 * math.sin(math.radians(8.0)), 100, False),  # just outside, in azimuth
    (50 * math.cos(math.radians(8.0)), 0, 100 + 50 * math.sin(math.radians(8.0)), False),  # and in elevation
    (-30.0, 0, 100, False),  # behind
])
def test_range_and_cone(write_mission, x, y, z, fires):
    # yaw and altitude gains 0: the shooter cannot turn or climb towards the target, so its nose stays on +x.
    gunner = shooter(yaw_gain=0.0)
    gunner["controller"]["altitude_gain"] = 0.0
    result = run(write_mission, mission([gunner, target(x, y, z)], duration=10))
    assert (result.teams["blue"].shots > 0) == fires


def test_fires_at_the_nearest_enemy_in_the_cone(write_mission):
    # Nearest of all is behind (ignored); of the two ahead, the nearer one is the target.
    tree = mission([shooter(yaw_gain=0.0), target(-20, 0, 100), target(60, 2, 100), target(30, -2, 100)], duration=5)
    replay = run(write_mission, tree).replay
    assert len(replay["shot_target"]) > 0 and set(replay["shot_target"]) == {3}


def test_no_fire_at_allies(write_mission):
    ally = entity("blue", 40, 0, 100, min_spacing=0)
    result = run(write_mission, mission([shooter(yaw_gain=0.0), ally, target(90, 0, 100)], duration=5))
    assert set(result.replay["shot_target"]) == {2}


@pytest.mark.parametrize("rate, gap", [(2.0, 0.5), (4.0, 0.3), (100.0, 0.1)])
def test_rate_limit(write_mission, rate, gap):
    # At most `rate` shots per second, and at most one per 0.1 s step.
    result = run(write_mission, mission([shooter(rate=rate), target(50, 0, 100)], duration=10))
    t = result.replay["shot_t"]
    assert np.allclose(np.diff(t), gap)
    assert t[0] == pytest.approx(0.1) and len(t) == int((10.0 - 0.1) / gap + 1e-9) + 1  # shots at 0.1 + k gap


def test_ammo_limit(write_mission):
    result = run(write_mission, mission([shooter(ammo=3, rate=10), target(50, 0, 100)], duration=10))
    assert result.teams["blue"].shots == 3


def test_one_hit_point_kills_and_credits_the_shooter(write_mission):
    tree = mission([shooter(dispersion_deg=1e-4), entity("red", 30, 0, 100, min_spacing=0)], duration=2)
    result = run(write_mission, tree)
    assert result.teams["blue"].kills == 1 and result.teams["red"].losses == 1
    assert result.teams["blue"].shots == 1  # nothing left to shoot at
    assert result.replay["kill_killer"].tolist() == [0] and result.replay["kill_victim"].tolist() == [1]
    assert not result.replay["alive"][-1, 1]


def _hit_rate(write_mission, tree, trials):
    sim = swarm_evolve.Simulator(write_mission(tree))
    shots = hits = 0
    for seed in range(trials):
        blue = sim.run(seed=seed).teams["blue"]
        shots += blue.shots
        hits += blue.hits
    assert shots == trials  # exactly one shot per one-step episode
    return hits


# Presented areas worked out by hand from the wireframes (engine/vehicle_mesh.cc):
#   quadcopter, level, seen along an arm: rhombus of the tips (+-0.25, 0) and body (0, +-0.08): 0.04 m^2;
#   fixed-wing head-on: hull of wingtips (+-1.45, +-0.012), fin top (0, 0.32), fuselage (0, -0.1): 0.6438 m^2.
@pytest.mark.parametrize("motion, heading, distance, area", [
    ("simple_quadrotor", 0.0, 25.0, 0.04),
    ("simple_aircraft", 180.0, 50.0, 0.6438),
])
def test_presented_area_hit_frequency(write_mission, motion, heading, distance, area):
    # One-step episodes (dt 1 ms, so the target moves 1.5 cm at most); each seed is one independent shot.
    speed = 15.0 if motion == "simple_aircraft" else 0.0
    tree = mission([shooter(), entity("red", distance + speed * 1e-3, 0, 100, motion=motion, heading=heading,
                                      speed=speed, min_spacing=0)], duration=1e-3, dt=1e-3)
    trials = 2000
    hits = _hit_rate(write_mission, tree, trials)
    assert within_binomial(hits, trials, p_hit(area, distance))


def test_noisy_cone_hit_frequency(write_mission):
    # Aim noise N(0, 0.5^2) on pitch and yaw; half-width w/2 = (pi/2) exp(-d/50) on each axis:
    # p = (2 Phi(w / 2 / 0.5) - 1)^2 = erf(w / (2 * 0.5 * sqrt 2))^2 -> 0.566 at 50 m (docs/weapons.md, noisy_cone).
    distance = 50.0
    tree = mission([shooter(hit_model="noisy_cone"), entity("red", distance, 0, 100, min_spacing=0)],
                   duration=1e-3, dt=1e-3)
    half = 0.5 * math.pi * math.exp(-distance / 50.0)
    p = math.erf(half / (0.5 * math.sqrt(2.0))) ** 2
    assert p == pytest.approx(0.566, abs=1e-3)
    trials = 2000
    assert within_binomial(_hit_rate(write_mission, tree, trials), trials, p)


def test_hits_come_from_the_shooter_stream(write_mission):
    # Adding a far-away unarmed group after the shooter changes no other stream, so no shot outcome.
    base = [shooter(), target(50, 0, 100)]
    far = entity("red", 4000, 4000, 100, count=3, spawn={"x": [3900, 4100], "y": [3900, 4100], "z": [90, 110]})
    a = run(write_mission, mission(base, duration=20), seed=11).replay["shot_hit"]
    b = run(write_mission, mission(base + [far], duration=20), seed=11).replay["shot_hit"]
    assert a.sum() > 0 and np.array_equal(a, b)
