"""Every motion model stays finite under extreme commands. No test-only controller exists, so the
extremes come from the real controllers driven past sense: gains of 100-10000 make them bang-bang (full
deflection, full or zero throttle, rotors at their limits), attitude limits near 90 deg and waypoints
straight overhead and below force loops, inversion and tumbling, and some start with no airspeed."""

from __future__ import annotations

import numpy as np
import pytest

from tests.physics.physics_helpers import fly

UP_DOWN = "entities.0.autonomy={plugin: waypoints, points: [[0, 0, 0], [0, 0, 400]], loop: true, capture_radius: 30}"
FAR_AND_HIGH = "entities.0.autonomy={plugin: waypoints, points: [[300, 0, 0], [0, 300, 300]], loop: true}"

CASES = {
    "fixed_wing_bang_bang_full_throttle": (
        "fixed_wing.yaml", UP_DOWN,
        "entities.0.controller={plugin: fixed_wing_pid, heading_kp: 1000, roll_kp: 1000, roll_kd: 0, "
        "pitch_kp: 1000, pitch_kd: 0, side_accel_kp: 1000, max_roll_deg: 89, max_pitch_deg: 89, min_throttle: 1}"),
    "fixed_wing_bang_bang_zero_throttle": (
        "fixed_wing.yaml", FAR_AND_HIGH,
        "entities.0.controller={plugin: fixed_wing_pid, heading_kp: 1000, roll_kp: 1000, pitch_kp: 1000, "
        "altitude_kp: 1000, max_roll_deg: 89, max_pitch_deg: 89, max_throttle: 0}"),
    "fixed_wing_from_rest_one_substep": (
        "fixed_wing.yaml", "entities.0.speed=0",
        "entities.0.motion={plugin: fixed_wing_6dof, spawn_trim: false, substeps: 1, max_h_lambda: 0}"),
    "fixed_wing_fast_dive_with_noise": (
        "fixed_wing.yaml", "entities.0.speed=100", "entities.0.autonomy={plugin: waypoints, points: [[0, 0, -5000]]}",
        "entities.0.motion={plugin: fixed_wing_6dof, gust_std: 10, gust_tau: 1, actuator_noise: 1}",
        "entities.0.controller={plugin: fixed_wing_pid, altitude_kp: 1000, max_pitch_deg: 89}"),
    "quadrotor_bang_bang": (
        "quadrotor.yaml", FAR_AND_HIGH,
        "entities.0.controller={plugin: quadrotor_pid, att_kp: 10000, att_kd: 0, yaw_kp: 10000, "
        "max_tilt_deg: 80, vel_xy_kp: 1000, max_accel: 1000, max_climb: 1000, max_speed: 1000}"),
    "quadrotor_rotors_at_limits": (
        "quadrotor.yaml", UP_DOWN,
        "entities.0.controller={plugin: quadrotor_pid, vel_z_kp: 10000, att_kp: 1000, att_kd: 1000, "
        "max_accel: 1000, max_climb: 1000}",
        "entities.0.motion={plugin: quadrotor, gust_std: 10, gust_tau: 1, actuator_noise: 1}"),
    "simple_aircraft_bang_bang": (
        "fixed_wing.yaml", UP_DOWN, "entities.0.motion={plugin: simple_aircraft}",
        "entities.0.controller={plugin: simple_aircraft_pid, heading_kp: 1000, altitude_kp: 1000, "
        "speed_kp: 1000, max_roll_deg: 89, max_pitch_deg: 89}"),
    "simple_quadrotor_bang_bang": (
        "quadrotor.yaml", FAR_AND_HIGH, "entities.0.motion={plugin: simple_quadrotor}",
        "entities.0.controller={plugin: simple_quadrotor_lqr, altitude_gain: 1000, yaw_gain: 1000, "
        "approach_time: 0.001}"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_stays_finite_under_extreme_commands(case):
    mission, *overrides = CASES[case]
    f = fly(mission, "run.duration=90", *overrides)
    for key in ("pos", "vel", "att"):
        assert np.isfinite(f.replay[key]).all(), key
    assert f.result.teams["blue"].nonfinite == 0
    assert f.replay["alive"].all()
    assert f.result.steps == 900


def test_the_extremes_are_extreme():
    # The bang-bang fixed-wing case really does leave normal flight: it rolls past 90 deg (inverted)
    # and pitches past 60 deg; the quadcopter case tumbles.
    f = fly(CASES["fixed_wing_bang_bang_full_throttle"][0], "run.duration=90",
            *CASES["fixed_wing_bang_bang_full_throttle"][1:])
    assert np.abs(f.att[:, 0]).max() > np.radians(90) and np.abs(f.att[:, 1]).max() > np.radians(60)
    f = fly(CASES["quadrotor_bang_bang"][0], "run.duration=90", *CASES["quadrotor_bang_bang"][1:])
    assert np.abs(f.att[:, 0]).max() > np.radians(90)
