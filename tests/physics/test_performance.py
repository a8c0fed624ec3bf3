"""fixed_wing_6dof's performance against the numbers its own equations give: glide ratio and best-glide
speed, full-throttle climb, level hold across the speed range, coordinated-turn radius, the stall and its
recovery. The reference values are solved here from the plugin's default parameters (the steady,
wings-level force balance with the elevator at moment trim), not taken from the simulator."""

from __future__ import annotations

import numpy as np
import pytest

from tests.physics.physics_helpers import G
from swarm_evolve import registry

P = {p.name: p.default_value for p in registry.find("motion", "fixed_wing_6dof").params}
WEIGHT = P["mass"] * G
INDUCED = 1.0 / (np.pi * P["oswald"] * P["b"] ** 2 / P["S"])  # 1 / (pi e AR)


def waypoint(x, y, z, **extra):
    keys = "".join(f", {k}: {v}" for k, v in extra.items())
    return f"entities.0.autonomy={{plugin: waypoints, points: [[{x}, {y}, {z}]]{keys}}}"


def coefficients(alpha):
    """C_L, C_D of the trimmed aircraft (C_m = 0 by the elevator) at angle of attack alpha: the model's
    stall blend (Beard & McLain eqs. 4.9-4.11 and our post-stall drag and moment)."""
    m, a0 = P["stall_sharpness"], np.radians(P["stall_alpha_deg"])
    e1, e2 = np.exp(-m * (alpha - a0)), np.exp(m * (alpha + a0))
    sigma = (1 + e1 + e2) / ((1 + e1) * (1 + e2))
    linear = P["CL0"] + P["CL_alpha"] * alpha
    normal = 2 * np.sign(alpha) * np.sin(alpha) ** 2
    cl = (1 - sigma) * linear + sigma * normal * np.cos(alpha)
    cd = (1 - sigma) * (P["CD_p"] + linear**2 * INDUCED) + sigma * (P["CD_p"] + 2 * np.sin(alpha) ** 2)
    cm = P["Cm0"] + (1 - sigma) * P["Cm_alpha"] * alpha - sigma * P["Cm_stall_arm"] * normal
    elevator = -cm / P["Cm_de"]
    return cl + P["CL_de"] * elevator, cd + P["CD_de"] * elevator


def steady(speed, throttle):
    """(alpha, gamma) of steady wings-level flight at `speed`: thrust throttle * min(T_max, eta P / V)
    along the body axis, lift + T sin(a) = W cos(g) and T cos(a) - D = W sin(g), solved by fixed point."""
    thrust = throttle * min(P["max_thrust"], P["prop_efficiency"] * P["engine_power"] / speed)
    qs = 0.5 * P["rho"] * speed**2 * P["S"]
    gamma = 0.0
    for _ in range(100):
        lo, hi = -0.2, np.radians(22.0)  # attached flow, below the lift peak
        for _ in range(100):
            alpha = 0.5 * (lo + hi)
            if coefficients(alpha)[0] * qs + thrust * np.sin(alpha) > WEIGHT * np.cos(gamma):
                hi = alpha
            else:
                lo = alpha
        gamma = np.arcsin((thrust * np.cos(alpha) - coefficients(alpha)[1] * qs) / WEIGHT)
    return alpha, gamma


def best_glide():
    """(L/D, airspeed) at the trimmed polar's best lift-to-drag ratio."""
    alphas = np.radians(np.linspace(0.0, 22.0, 22001))
    cl, cd = coefficients(alphas)
    k = np.argmax(cl / cd)
    ratio = cl[k] / cd[k]
    speed = np.sqrt(2 * WEIGHT * np.cos(np.arctan(1 / ratio)) / (P["rho"] * P["S"] * cl[k]))
    return ratio, speed


def glide(fixed_wing, speed):
    """Power off from 1500 m, descend mode holding `speed`: (glide ratio, mean airspeed) after 30 s."""
    f = fixed_wing("run.duration=90", f"entities.0.speed={speed}", "entities.0.spawn.z=[1500, 1500]",
                   "entities.0.controller.max_throttle=0", waypoint(50000, 0, 0, speed=speed))
    m = f.t >= 30.0
    distance = np.linalg.norm(f.pos[m, :2][-1] - f.pos[m, :2][0])
    return distance / (f.pos[m, 2][0] - f.pos[m, 2][-1]), f.speed[m].mean()


def test_best_glide_matches_the_drag_polar(fixed_wing):
    # Eq. 4.11's polar C_D = C_Dp + C_L^2 / (pi e AR) has its best L/D, 1 / (2 sqrt(C_Dp / (pi e AR))) =
    # 15.7, at C_L* = sqrt(C_Dp pi e AR) = 1.37. The elevator's trim lift (C_L_de de < 0) lowers the
    # trimmed aircraft's best to 15.3, at 17.0 m/s.
    ratio, speed = best_glide()
    book = 1 / (2 * np.sqrt(P["CD_p"] * INDUCED))
    assert book == pytest.approx(15.7, abs=0.05)
    assert ratio == pytest.approx(book, rel=0.04) and 16.0 < speed < 18.0
    # The simulated glide at that speed has that ratio, and beats the glides 3 m/s either side of it.
    flown, airspeed = glide(fixed_wing, round(speed, 2))
    assert airspeed == pytest.approx(speed, abs=0.1)
    assert flown == pytest.approx(ratio, rel=0.01)
    for other in (speed - 3.0, speed + 3.0):
        slower_or_faster, _ = glide(fixed_wing, round(other, 2))
        assert slower_or_faster < flown


@pytest.mark.parametrize("speed", [20.0, 25.0, 30.0])
def test_glide_ratio_at_speed(fixed_wing, speed):
    # Off best glide the ratio is the polar's L / D at the lift that speed needs: 11.8 at 25 m/s.
    alpha, gamma = steady(speed, 0.0)
    flown, airspeed = glide(fixed_wing, speed)
    assert airspeed == pytest.approx(speed, abs=0.1)
    assert flown == pytest.approx(1 / np.tan(-gamma), rel=0.01)


def test_full_throttle_climb_at_25_m_s(fixed_wing):
    # Climb mode: full throttle, pitch holding 25 m/s. The rate is the excess power over the weight,
    # (eta P - D V) / W with the climb's own lift: 3.6 m/s for a 1 kW engine at eta 0.75.
    alpha, gamma = steady(25.0, 1.0)
    expected = 25.0 * np.sin(gamma)
    assert 3.0 < expected < 4.0
    f = fixed_wing("run.duration=80", waypoint(50000, 0, 1000, speed=25))
    m = f.t >= 40.0  # the pitch-for-airspeed loop has taken out the climb entry's overspeed
    assert np.abs(f.speed[m] - 25.0).max() < 0.05
    assert f.vel[m, 2].mean() == pytest.approx(expected, rel=0.005)


@pytest.mark.parametrize("speed", [16.0, 18.0, 25.0, 35.0])
def test_level_hold_across_the_speed_range(fixed_wing, speed):
    # From just above the stall (15.75 m/s at the limiter's 23 deg) to near the top speed (36.6 m/s).
    f = fixed_wing("run.duration=60", f"entities.0.speed={speed}", waypoint(50000, 0, 200, speed=speed))
    m = f.t >= 20.0
    assert np.abs(f.pos[m, 2] - 200.0).max() < 2.0
    assert np.abs(f.speed[m] - speed).max() < 0.5


@pytest.mark.parametrize("bank", [20.0, 30.0, 45.0])
def test_coordinated_turn_radius(fixed_wing, bank):
    # Bank limited to `bank` and a waypoint inside the turning circle: the aircraft orbits with the bank
    # command saturated. A level coordinated turn has radius V^2 / (g tan(phi_cmd)).
    f = fixed_wing("run.duration=120", f"entities.0.controller.max_roll_deg={bank}", waypoint(0, 60, 200))
    m = f.t >= 60.0
    # The autopilot holds the lift vector's bank mu on the command: sin(mu) cos(gamma) = sin(phi) cos(theta)
    # with no sideslip; the Euler roll phi is a little steeper (45.5 deg for 45).
    roll, pitch = f.att[m, 0], f.att[m, 1]
    gamma = np.arctan2(f.vel[m, 2], np.linalg.norm(f.vel[m, :2], axis=1))
    mu = np.arcsin(np.sin(roll) * np.cos(pitch) / np.cos(gamma))
    assert np.abs(np.degrees(mu) - bank).max() < 0.1, "bank off its command"
    x, y = f.pos[m, 0], f.pos[m, 1]
    a = np.c_[2 * x, 2 * y, np.ones_like(x)]
    cx, cy, c = np.linalg.lstsq(a, x**2 + y**2, rcond=None)[0]
    radius = np.sqrt(c + cx**2 + cy**2)
    assert np.abs(np.hypot(x - cx, y - cy) - radius).max() < 0.01 * radius, "not a circle"
    v = np.linalg.norm(f.vel[m, :2], axis=1).mean()
    expected = v**2 / (G * np.tan(np.radians(bank)))
    assert radius == pytest.approx(expected, rel=0.015)


def alpha_of(f):
    """Angle of attack of a wings-level flight: pitch minus flight-path angle."""
    return f.att[:, 1] - np.arctan2(f.vel[:, 2], np.linalg.norm(f.vel[:, :2], axis=1))


def test_recovers_from_a_power_on_stall_entry(fixed_wing):
    # Spawned at 5 m/s, a third of the 15.75 m/s stall speed, with no trim: the wing stalls as the
    # aircraft drops (alpha past 30 deg). The autopilot, at full power, pitches for airspeed and is back
    # in trimmed level flight at the commanded 25 m/s, having lost under 50 m.
    f = fixed_wing("run.duration=90", "entities.0.speed=5", "entities.0.motion.spawn_trim=false",
                   waypoint(50000, 0, 200, speed=25))
    alpha = alpha_of(f)
    assert alpha[f.t < 5.0].max() > np.radians(30.0), "did not stall"
    assert f.pos[:, 2].min() > 200.0 - 50.0
    m = f.t >= 60.0
    assert np.abs(f.speed[m] - 25.0).max() < 0.5
    assert np.abs(alpha[m] - steady(25.0, 0.0)[0]).max() < np.radians(8.0)
    assert np.abs(f.pos[m, 2] - 200.0).max() < 2.0


def test_alpha_limiter_and_pitch_break(fixed_wing):
    # Power off and asked for 8 m/s, half the stall speed: the limiter holds alpha near 23 deg, and the
    # aircraft glides slowly instead of stalling.
    slow = ("run.duration=90", "entities.0.spawn.z=[2000, 2000]", "entities.0.controller.min_speed=5",
            "entities.0.controller.max_throttle=0", waypoint(50000, 0, 0, speed=8))
    f = fixed_wing(*slow)
    m = f.t >= 45.0
    assert alpha_of(f)[m].max() < np.radians(24.5)  # measured 24.0: the limiter acts through the pitch loop
    assert f.speed[m].mean() > 15.0
    # Without the limiter the pitch loop holds the elevator full up and the wing stalls. With the
    # post-stall pitch break the nose keeps dropping out of it (alpha swings back below 15 deg, mean
    # below alpha_0 = 27 deg); with a linear C_m (Cm_stall_arm = 0) it locks into a deep stall (alpha
    # 64-112 deg, measured) and never flies again.
    def alpha_late(*extra):
        g = fixed_wing(*slow, "entities.0.controller.max_alpha_deg=89", "entities.0.controller.max_pitch_deg=60",
                       *extra)
        return np.degrees(alpha_of(g)[g.t >= 45.0])
    broken = alpha_late()
    assert broken.max() > 30.0 and broken.min() < 15.0 and broken.mean() < 27.0
    assert alpha_late("entities.0.motion.Cm_stall_arm=0").min() > 45.0
