"""quadrotor flown by quadrotor_pid: hover, rotor-speed balance, drag, waypoint flight, substeps.
Still air and no actuator noise unless a test turns them on."""

from __future__ import annotations

import numpy as np

HOLD = "entities.0.autonomy={plugin: waypoints, points: [[0, 0, 100]]}"


def test_hover_holds_position_for_30_s(quadrotor):
    for autonomy in (HOLD, "entities.0.autonomy={plugin: straight}"):
        f = quadrotor("run.duration=30", autonomy)
        assert f.t[-1] >= 30 - 1e-9
        assert np.linalg.norm(f.pos - f.pos[0], axis=1).max() <= 0.5


def test_hover_needs_about_822_rad_s(quadrotor):
    # 4 c_T w^2 = m g at w = 821.6 rad/s: rotors capped at 800 rad/s cannot hold the quadcopter up, a
    # floor of 850 rad/s pushes it up, and 830 is enough to hover.
    def climb(*motion):
        f = quadrotor("run.duration=10", HOLD, *motion)
        return f.pos[-1, 2] - f.pos[0, 2]
    assert climb("entities.0.motion.max_rotor=800") < -5.0
    assert climb("entities.0.motion.min_rotor=850") > 5.0
    assert abs(climb("entities.0.motion.max_rotor=830")) < 0.5


def test_drag_sets_the_cruise_tilt(quadrotor):
    # Steady 12 m/s level flight: the thrust tilts forward by atan(1/2 c_D V^2 / (m g)).
    f = quadrotor("run.duration=30", "entities.0.autonomy={plugin: straight, speed: 12}")
    m = f.t >= 20.0
    assert np.abs(f.speed[m] - 12.0).max() < 0.3
    expected = np.arctan(0.5 * 0.058 * 12.0**2 / (1.5 * 9.81))
    assert abs(-f.att[m, 1].mean() - expected) < np.radians(1.0)  # nose down, pitch < 0
    assert np.abs(f.pos[:, 2] - 100.0).max() < 1.0


def test_reaches_a_waypoint_100_m_away(quadrotor):
    f = quadrotor("run.duration=40", "entities.0.autonomy={plugin: waypoints, points: [[60, -80, 110]]}")
    goal = np.array([60.0, -80.0, 110.0])
    miss = np.linalg.norm(f.pos - goal, axis=1)
    assert miss[0] > 99.0
    arrived = np.argmax(miss < 1.0)
    assert miss[arrived] < 1.0 and f.t[arrived] <= 25.0
    assert miss[f.t >= f.t[arrived]].max() < 2.0  # and stays there
    assert np.linalg.norm(f.vel[:, :2], axis=1).max() <= 16.5  # the 15 m/s limit held, give or take the loop


def test_hover_with_the_default_disturbances_stays_close(quadrotor):
    # The general defaults: gust sigma 1 m/s per axis drawn per episode, actuator noise 2% of the rotor range.
    f = quadrotor("run.duration=30", HOLD, "entities.0.motion={plugin: quadrotor}")
    assert np.linalg.norm(f.pos - f.pos[0], axis=1).max() <= 3.0
    assert np.linalg.norm(f.pos - f.pos[0], axis=1).max() > 1e-3  # the disturbances did act


def test_default_substeps_and_20_agree(quadrotor):
    # The default is 2 RK4 substeps per 0.1 s step (docs/models.md); measured difference ~2e-6 m.
    common = ("run.duration=30", "entities.0.autonomy={plugin: waypoints, points: [[100, 50, 120]]}")
    f2 = quadrotor(*common)
    f20 = quadrotor(*common, "entities.0.motion.substeps=20")
    assert np.linalg.norm(f2.pos - f20.pos, axis=1).max() <= 0.01


def test_published_attitude_convention(quadrotor):
    # Facing east, sent 8 m to its left (north; inside yaw_radius, so it does not turn): it banks left
    # wing down, which the engine publishes as a positive roll (as simple_aircraft: roll > 0 turns CCW).
    f = quadrotor("run.duration=10", "entities.0.autonomy={plugin: waypoints, points: [[0, 8, 100]]}")
    assert f.att[f.t < 1.0, 0].max() > np.radians(5)
    assert np.abs(f.att[:, 2]).max() < np.radians(1)
    assert abs(f.pos[-1, 1] - 8.0) < 0.5


def test_hover_attitude_rms_under_the_default_actuator_noise(quadrotor):
    # Still air, the model's default actuator noise (0.2 % of the rotor range; docs/models.md): roll and
    # pitch stay within about a degree RMS (measured 0.8-1.1 deg over these seeds). The general 2 % gave
    # 8-10 deg.
    for seed in (1, 2, 3):
        f = quadrotor("run.duration=60", HOLD, "entities.0.motion={plugin: quadrotor, gust_std: 0}", seed=seed)
        m = f.t >= 10.0
        rms = np.degrees(np.sqrt(np.mean(f.att[m, :2] ** 2, axis=0)))
        assert (rms < 1.5).all() and (rms > 0.3).all(), rms
