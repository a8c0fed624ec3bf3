"""Small missions for the combat tests: a fixed shooter, targets placed by hand, written as YAML."""

from __future__ import annotations

import math

import numpy as np


def entity(team, x, y, z, motion="simple_quadrotor", heading=0.0, speed=0.0, autonomy=None, count=1, **extra):
    """One group of `count` agents spawned at exactly (x, y, z) (a box for count > 1 via `spawn=`)."""
    e = {"team": team, "count": count, "heading_deg": heading, "speed": speed,
         "spawn": {"x": [x, x], "y": [y, y], "z": [z, z]},
         "motion": {"plugin": motion}, "autonomy": autonomy or {"plugin": "straight"}}
    if motion == "simple_aircraft":
        e["controller"] = {"plugin": "simple_aircraft_pid"}
    e.update(extra)
    return e


def shooter(z=100.0, heading=0.0, yaw_gain=1.0, pursue=False, **gun):
    """A blue quadcopter defender at (0, 0, z) = its base's station, holding station (pursue off) and
    firing the gun at whatever enemy is within 300 m. yaw_gain 0 keeps its nose where it was spawned."""
    return entity("blue", 0.0, 0.0, z, heading=heading, min_spacing=0,
                  autonomy={"plugin": "defender", "station_radius": 0, "station_altitude": z,
                            "station_altitude_spread": 0, "pursue": pursue},
                  controller={"plugin": "simple_quadrotor_lqr", "yaw_gain": yaw_gain},
                  weapon={"plugin": "gun", **gun})


def mission(entities, duration=10.0, dt=0.1, interactions=(), seed=3, blue_base=(0, 0, 0), red_base=(5000, 0, 0),
            end_conditions=("time_limit",)):
    return {
        "name": "combat_test",
        "run": {"dt": dt, "duration": duration, "seed": seed, "end_conditions": list(end_conditions)},
        "teams": [{"name": "blue", "base": list(blue_base)}, {"name": "red", "base": list(red_base)}],
        "entities": list(entities),
        "interactions": [{"plugin": p} if isinstance(p, str) else p for p in interactions],
    }


def p_hit(area, distance, sigma_deg=0.5):
    """docs/weapons.md, presented_area: p = 1 - exp(-A / A_disp), A_disp = pi (d tan sigma_d)^2."""
    spread = distance * math.tan(math.radians(sigma_deg))
    return 1.0 - math.exp(-area / (math.pi * spread * spread))


def within_binomial(hits, n, p, sigmas=4.0):
    return abs(hits / n - p) <= sigmas * math.sqrt(p * (1 - p) / n)


def replay_equal(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    return all(np.array_equal(np.asarray(a[k]), np.asarray(b[k])) for k in a)
