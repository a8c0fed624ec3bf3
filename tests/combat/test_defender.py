"""The `defender` autonomy (docs/weapons.md): stations that cover the base, holding them, engaging attackers."""

import numpy as np
import pytest

import swarm_evolve
from tests.combat.combat_helpers import entity, mission

STATION_RADIUS = 200.0


def defenders(count=4, **autonomy):
    # Tight stop radius and a short approach time so each defender settles within ~1 m of its station.
    return entity("red", 0, 0, 30, count=count, spawn={"x": [-20, 20], "y": [-20, 20], "z": [20, 40]},
                  autonomy={"plugin": "defender", **autonomy},
                  controller={"plugin": "simple_quadrotor_lqr", "stop_radius": 1, "approach_time": 3},
                  weapon={"plugin": "gun"})


def test_stations_cover_the_base_and_are_held(write_mission):
    tree = mission([defenders()], duration=40, blue_base=(-3000, 0, 0), red_base=(0, 0, 0))
    sim = swarm_evolve.Simulator(write_mission(tree))
    final = []
    for seed in range(200):
        replay = sim.run(seed=seed, record=True).replay
        assert np.abs(replay["vel"][-1]).max() < 0.05  # settled: holding, not drifting
        assert np.abs(replay["pos"][-1] - replay["pos"][-20]).max() < 0.1  # still over the last 2 s
        final.append(replay["pos"][-1])
    p = np.array(final)  # (seed, defender, xyz); each ~ its station
    assert np.abs(p[..., :2]).max() <= STATION_RADIUS + 1.5
    assert p[..., 2].min() >= 10 - 0.5 and p[..., 2].max() <= 110 + 0.5
    # Defender k holds the k-th quarter of the square's perimeter: the wedge k*90 deg +- 45 deg
    # (east, north, west, south), so four defenders always surround the base.
    angle = np.degrees(np.arctan2(p[..., 1], p[..., 0]))
    far = np.hypot(p[..., 0], p[..., 1]) > 20  # near the base a 1 m hold error can cross a wedge edge
    for k in range(4):
        offset = (angle[:, k] - 90.0 * k + 180.0) % 360.0 - 180.0
        assert np.abs(offset[far[:, k]]).max() <= 45 + 5
    # Together uniform over the square: dx, dy ~ U(-200, 200), standard deviation 200 / sqrt(3).
    for axis in (0, 1):
        assert p[..., axis].mean() == pytest.approx(0.0, abs=12.0)
        assert p[..., axis].std() == pytest.approx(STATION_RADIUS / np.sqrt(3.0), rel=0.08)


def test_defenders_hold_then_engage_an_arriving_attacker(write_mission):
    attacker = entity("blue", -1500, 0, 60, motion="simple_aircraft", speed=25,
                      autonomy={"plugin": "waypoints", "mode": "enemy_base", "speed": 25})
    tree = mission([defenders(), attacker], duration=70, blue_base=(-3000, 0, 0), red_base=(0, 0, 0),
                   interactions=["base_collision"])
    result = swarm_evolve.Simulator(write_mission(tree)).run(seed=5, record=True)
    replay = result.replay
    t, pos, alive = replay["t"], replay["pos"], replay["alive"]
    gap = np.linalg.norm(pos[:, :4] - pos[:, 4:5], axis=2)  # (T, defender) distance to the attacker
    first_in_range = np.argmax((gap <= 300.0).any(axis=1))
    assert first_in_range > 0 and t[first_in_range] > 35.0
    # Before it arrives: stations held, no shots.
    settled = (t > 25.0) & (t < t[first_in_range])
    assert np.abs(replay["vel"][settled][:, :4]).max() < 0.5
    assert result.teams["red"].shots > 0
    assert replay["shot_t"].min() >= t[first_in_range] - 1e-9
    assert set(replay["shot_shooter"]) <= {0, 1, 2, 3} and set(replay["shot_target"]) == {4}
    # The first defender to fire had left its station towards the attacker (pursue is on by default)
    # and faced it: the gun only fires inside the 7.5 deg nose cone.
    k = int(replay["shot_shooter"][0])
    frame = int(round(replay["shot_t"][0] / 0.1))
    moved = pos[frame, k] - pos[first_in_range, k]
    assert np.linalg.norm(moved) > 1.0 and moved.dot(pos[first_in_range, 4] - pos[first_in_range, k]) > 0
    to_attacker = pos[frame, 4] - pos[frame, k]
    bearing = np.arctan2(to_attacker[1], to_attacker[0])
    yaw = replay["att"][frame, k, 2]
    assert abs((yaw - bearing + np.pi) % (2 * np.pi) - np.pi) <= np.radians(7.5)
    assert result.teams["red"].kills + result.teams["blue"].base_hits >= 1  # it was stopped or got through
    assert not alive[-1, 4]


def test_engaged_defender_matches_altitude_but_not_below_the_floor(write_mission):
    # An enemy hovering at 3 m: the defender descends to the 10 m floor, not to 3 m.
    low = entity("red", 40, 0, 3, min_spacing=0, weapon={"plugin": "gun", "hit_points": 1e9})
    guard = entity("blue", 0, 0, 60, min_spacing=0,
                   autonomy={"plugin": "defender", "station_radius": 0, "station_altitude": 60,
                             "station_altitude_spread": 0, "pursue": False},
                   controller={"plugin": "simple_quadrotor_lqr"})
    replay = swarm_evolve.Simulator(write_mission(mission([guard, low], duration=30))).run(record=True).replay
    assert replay["pos"][-1, 0, 2] == pytest.approx(10.0, abs=0.5)
    assert np.hypot(*replay["pos"][-1, 0, :2]) < 1.0  # pursue off: it stayed on its station
