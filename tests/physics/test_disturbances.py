"""Wind and actuator noise: their physics, determinism, and that at zero they are exactly off."""

from __future__ import annotations

import numpy as np
import pytest

from tests.physics.physics_helpers import fly

MODELS = {
    "fixed_wing.yaml": "entities.0.autonomy={plugin: waypoints, points: [[2000, 2000, 250]]}",
    "quadrotor.yaml": "entities.0.autonomy={plugin: waypoints, points: [[50, 30, 110]]}",
}
DEFAULTS = "entities.0.motion.gust_std=1", "entities.0.motion.actuator_noise=0.02"  # the general defaults (docs/models.md)


def same(a, b) -> bool:
    return all(np.array_equal(a.replay[k], b.replay[k]) for k in ("pos", "vel", "att", "alive"))


@pytest.mark.parametrize("mission", sorted(MODELS))
def test_noise_on_seeds_differ_and_a_seed_repeats(mission):
    # The spawn box is a point, so only the disturbances can make two seeds differ.
    args = (mission, "run.duration=20", MODELS[mission], *DEFAULTS)
    a, b, c = fly(*args, seed=1), fly(*args, seed=1), fly(*args, seed=2)
    assert same(a, b)
    assert not same(a, c)
    for extra in ("entities.0.motion.gust_std=0", "entities.0.motion.actuator_noise=0"):  # each alone acts
        assert not same(fly(*args, extra, seed=1), fly(*args, extra, seed=2))
    gm = (*args, "entities.0.motion.gust_tau=5")  # Gauss-Markov gusts repeat too
    assert same(fly(*gm, seed=3), fly(*gm, seed=3)) and not same(fly(*gm, seed=3), fly(*args, seed=3))


@pytest.mark.parametrize("mission", sorted(MODELS))
def test_zero_disturbances_are_exactly_off(mission):
    # gust_std = 0 and actuator_noise = 0 (the test missions' setting): no draw, so the seed has no effect
    # at all, even with a mean wind and a Gauss-Markov time constant set.
    args = (mission, "run.duration=20", MODELS[mission])
    assert same(fly(*args, seed=1), fly(*args, seed=99))
    windy = (*args, "entities.0.motion.wind_x=3", "entities.0.motion.gust_tau=5")
    assert same(fly(*windy, seed=1), fly(*windy, seed=99))
    assert not same(fly(*windy, seed=1), fly(*args, seed=1))


def test_fixed_wing_tailwind_and_crosswind(fixed_wing):
    # The autopilot holds airspeed and ground track: a 5 m/s tailwind adds 5 m/s of ground speed; a 5 m/s
    # wind from the south makes it crab, nose right of its track by asin(5 / 25).
    f = fixed_wing("run.duration=40", "entities.0.motion.wind_x=5")
    m = f.t >= 20.0
    assert np.abs(f.speed[m] - 30.0).max() < 0.5
    f = fixed_wing("run.duration=40", "entities.0.motion.wind_y=5")
    m = f.t >= 20.0
    assert np.abs(f.course[m]).max() < np.radians(1.0)
    crab = -f.att[m, 2].mean()
    assert abs(crab - np.arcsin(5.0 / 25.0)) < np.radians(1.5)
    assert np.abs(f.pos[:, 2] - 200.0).max() < 3.0


def test_quadrotor_holds_station_in_wind(quadrotor):
    # A steady 6 m/s east wind: the quadcopter leans into it by atan(1/2 c_D w^2 / (m g)) and, once its
    # velocity integrators have caught up, holds its point.
    f = quadrotor("run.duration=40", "entities.0.motion.wind_x=6",
                  "entities.0.autonomy={plugin: waypoints, points: [[0, 0, 100]]}")
    m = f.t >= 25.0
    assert np.linalg.norm(f.pos[m] - [0, 0, 100], axis=1).max() < 0.5
    lean = np.arctan(0.5 * 0.058 * 36.0 / (1.5 * 9.81))
    assert abs(f.att[m, 1].mean() - lean) < np.radians(0.5)  # yaw 0 faces the wind: nose up
