"""fixed_wing_6dof flown by fixed_wing_pid: trim, step responses, turn geometry, glide and energy, and the
integrator's convergence in its substeps. Still air and no actuator noise unless a test turns them on."""

from __future__ import annotations

import numpy as np

from tests.physics.physics_helpers import G, wrap


def waypoint(x, y, z, **extra):
    keys = "".join(f", {k}: {v}" for k, v in extra.items())
    return f"entities.0.autonomy={{plugin: waypoints, points: [[{x}, {y}, {z}]]{keys}}}"


def test_trim_level_flight_holds_altitude_and_airspeed(fixed_wing):
    f = fixed_wing("run.duration=60")
    assert f.t[-1] >= 60 - 1e-9
    assert np.abs(f.pos[:, 2] - 200.0).max() <= 2.0
    assert np.abs(f.speed - 25.0).max() <= 1.0
    assert np.abs(f.pos[:, 1]).max() < 1.0  # and it keeps its heading


def test_trim_throttle_lies_inside_its_range(fixed_wing):
    # Level flight at 25 m/s needs T = throttle * 50 N with throttle strictly inside (0, 1): the aircraft
    # still holds trim with its throttle confined to [0.1, 0.5] ...
    f = fixed_wing("run.duration=60", "entities.0.controller.min_throttle=0.1",
                   "entities.0.controller.max_throttle=0.5")
    assert np.abs(f.pos[:, 2] - 200.0).max() <= 2.0 and np.abs(f.speed - 25.0).max() <= 1.0
    # ... but not with it stuck at 0.1 (too little thrust: it cannot hold both altitude and speed).
    f = fixed_wing("run.duration=60", "entities.0.controller.min_throttle=0.1",
                   "entities.0.controller.max_throttle=0.1")
    assert np.abs(f.pos[:, 2] - 200.0).max() > 2.0 or np.abs(f.speed - 25.0).max() > 1.0


def test_heading_step_of_90_degrees(fixed_wing):
    # Spawn heading 0 (east), a waypoint 5 km north: a 90 deg step to the left.
    f = fixed_wing("run.duration=40", waypoint(0, 5000, 200))
    goal = np.array([0.0, 5000.0])
    bearing = np.arctan2(goal[1] - f.pos[:, 1], goal[0] - f.pos[:, 0])
    error = np.degrees(wrap(f.course - bearing))  # > 0: turned past the goal
    assert error.max() <= 10.0, "overshoot"
    settled = np.abs(error) <= 3.0
    late = f.t >= 20.0
    assert settled[late].all(), "not settled within 20 s"
    # It turned left (CCW, yaw increasing) with a positive roll, the published convention.
    assert f.att[f.t < 3, 0].max() > np.radians(20)


def test_altitude_step_of_20_m(fixed_wing):
    for target in (220.0, 180.0):
        f = fixed_wing("run.duration=60", waypoint(20000, 0, target))
        late = f.t >= 20.0
        assert np.abs(f.pos[late, 2] - target).max() <= 2.0
        assert np.abs(f.pos[:, 2] - target).max() >= 15.0  # it did start 20 m away


def test_steady_banked_turn_radius(fixed_wing):
    # Roll limited to 30 deg and a waypoint inside the turning circle: the aircraft orbits with its bank
    # saturated. In a steady level coordinated turn the radius is V^2 / (g tan(phi)).
    f = fixed_wing("run.duration=90", "entities.0.controller.max_roll_deg=30", waypoint(0, 60, 200))
    m = f.t >= 30.0
    roll = np.abs(f.att[m, 0])
    assert np.ptp(roll) < np.radians(2.0), "bank not steady"
    assert np.radians(20) < roll.mean() <= np.radians(31)
    x, y = f.pos[m, 0], f.pos[m, 1]
    a = np.c_[2 * x, 2 * y, np.ones_like(x)]
    cx, cy, c = np.linalg.lstsq(a, x**2 + y**2, rcond=None)[0]
    radius = np.sqrt(c + cx**2 + cy**2)
    residual = np.abs(np.hypot(x - cx, y - cy) - radius).max()
    assert residual < 0.05 * radius, "not a circle"
    v = np.linalg.norm(f.vel[m, :2], axis=1).mean()
    expected = v**2 / (G * np.tan(roll.mean()))
    assert abs(radius - expected) <= 0.15 * expected


def test_power_off_glide_ratio_and_energy(fixed_wing):
    # No thrust at all (max_throttle 0), a goal far ahead on the ground: the autopilot's descend mode
    # holds 25 m/s with pitch, a steady glide.
    f = fixed_wing("run.duration=100", "entities.0.spawn.z=[600, 600]", "entities.0.controller.max_throttle=0",
                   waypoint(50000, 0, 0))
    m = f.t >= 20.0
    distance = np.linalg.norm(f.pos[m, :2][-1] - f.pos[m, :2][0])
    height = f.pos[m, 2][0] - f.pos[m, 2][-1]
    assert height > 50.0
    assert 5.0 <= distance / height <= 20.0
    # Without thrust (and without wind) the total energy 1/2 m V^2 + m g h can only fall.
    energy = 0.5 * f.speed**2 + G * f.pos[:, 2]  # per unit mass
    assert np.diff(energy).max() <= 1e-6 * energy[0]
    assert energy[-1] < energy[0] - 100.0


def test_unpowered_energy_never_grows_in_violent_manoeuvres(fixed_wing):
    # Aerodynamics only take energy out: even bang-bang surfaces with throttle 0 cannot add energy.
    f = fixed_wing("run.duration=60", "entities.0.controller.max_throttle=0",
                   "entities.0.controller.heading_kp=100", "entities.0.controller.roll_kp=100",
                   "entities.0.controller.pitch_kp=100", "entities.0.controller.max_roll_deg=80",
                   waypoint(-3000, 100, 600))
    energy = 0.5 * f.speed**2 + G * f.pos[:, 2]
    assert np.diff(energy).max() <= 1e-3 * energy[0]


def test_default_substeps_and_20_agree(fixed_wing):
    # By default the substeps follow the airspeed (docs/models.md): 2 per 0.1 s step at cruise. Over a
    # 30 s climbing turn they stay within 5 cm of 20 substeps (measured: ~1 mm).
    common = ("run.duration=30", waypoint(0, 3000, 230))
    f2 = fixed_wing(*common)
    f20 = fixed_wing(*common, "entities.0.motion.substeps=20")
    assert np.linalg.norm(f2.pos - f20.pos, axis=1).max() <= 0.05
    # and the comparison is not vacuous: one substep per step is visibly different from twenty
    f1 = fixed_wing(*common, "entities.0.motion.max_h_lambda=0")
    assert np.linalg.norm(f1.pos - f20.pos, axis=1).max() > 10 * np.linalg.norm(f2.pos - f20.pos, axis=1).max()


def test_substeps_follow_the_airspeed_in_a_steep_fast_dive(fixed_wing):
    # The fastest mode, roll subsidence, scales with airspeed (about -0.45 Va 1/s for the Aerosonde).
    # Diving at 70 m/s (a 45 deg dive), beyond what the missions fly (<= 51 m/s), it reaches -31 1/s: one
    # substep (h lambda = -3.1) is outside RK4's stability interval and diverges; the default takes 4
    # there (h |lambda| <= 1) and stays stable and close to twenty.
    dive = ("run.duration=40", "entities.0.spawn.z=[3000, 3000]", "entities.0.controller.max_speed=150",
            "entities.0.controller.max_pitch_deg=45", "entities.0.controller.speed_pitch_kp=0.5",
            waypoint(3000, 2000, 0, speed=150))
    f2 = fixed_wing(*dive)
    f20 = fixed_wing(*dive, "entities.0.motion.substeps=20")
    assert f20.speed.max() > 65.0
    assert abs(f2.speed.max() - f20.speed.max()) < 0.02 * f20.speed.max()
    assert np.linalg.norm(f2.pos - f20.pos, axis=1).max() < 0.02 * np.linalg.norm(f20.pos[-1] - f20.pos[0])
    f1 = fixed_wing(*dive, "entities.0.motion.max_h_lambda=0")
    assert f1.result.teams["blue"].nonfinite == 1 or f1.speed.max() > 1e3
