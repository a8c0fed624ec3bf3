"""The engine's own atan2, asin and cos(2 pi u) (cpp/src/engine/fast_math.h, run on SIMD lanes by
cpp/src/plugins/motion/lane_math.h) are accurate to a few ulp over their whole domains. References are computed in
numpy's long double (80-bit on x86), so their own rounding does not count against the kernels."""

import numpy as np
import pytest

from swarm_evolve import _core


LD = np.longdouble


def ulps(got, want):
    """|got - want| in units of the last place of want rounded to double."""
    want64 = want.astype(float)
    return (np.abs(got.astype(LD) - want) / np.spacing(np.maximum(np.abs(want64), np.finfo(float).tiny))).astype(float)


def atan2_inputs():
    """Angles all round at radii over 16 decades, and the points where the reduction switches."""
    rng = np.random.default_rng(1)
    angles = rng.uniform(-np.pi, np.pi, 200_000)
    radii = 10.0 ** rng.uniform(-8, 8, angles.size)
    y, x = radii * np.sin(angles), radii * np.cos(angles)
    # The sector boundaries tan(k pi / 24) and the octant diagonals, where the reduction switches.
    edges = np.tan(np.array([1, 3, 5]) * np.pi / 24)
    y = np.concatenate([y, edges, -edges, [1.0, -1.0, 1.0, -1.0], edges * 1e300])
    x = np.concatenate([x, np.ones(3), -np.ones(3), [1.0, 1.0, -1.0, -1.0], np.ones(3) * 1e300])
    return y, x


SPECIAL = np.array([0.0, -0.0, 1.0, -1.0, np.inf, -np.inf, np.nan, 1e-320, -1e-320, 1e308, -1e308])


@pytest.mark.parametrize("name", ["atan2", "atan2_loop"])
def test_atan2_matches_libm_in_every_octant_and_sector(name):
    y, x = atan2_inputs()
    got = _core._testing.lane_function(name, y, x)
    assert ulps(got, np.arctan2(y.astype(LD), x.astype(LD))).max() <= 4


def test_atan2_on_vectors_gives_the_loops_bits():
    # The air data runs atan2 on vectors, the Euler angles in a loop over the lanes (lane_math.h): one
    # kernel, so the two must agree to the bit, special values (zeros of either sign, infinities, NaN,
    # subnormals) included.
    y, x = atan2_inputs()
    yy, xx = np.meshgrid(SPECIAL, SPECIAL)
    y, x = np.concatenate([y, yy.ravel()]), np.concatenate([x, xx.ravel()])
    vector = _core._testing.lane_function("atan2", y, x)
    loop = _core._testing.lane_function("atan2_loop", y, x)
    assert np.array_equal(vector.view(np.uint64), loop.view(np.uint64))


def test_atan2_of_axes_and_zero():
    y = np.array([0.0, 1.0, 0.0, -1.0, 0.0, 5.0, -5.0])
    x = np.array([1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0])
    want = [0.0, np.pi / 2, np.pi, -np.pi / 2, 0.0, np.pi / 2, -np.pi / 2]
    assert np.allclose(_core._testing.lane_function("atan2", y, x), want, rtol=0, atol=4e-16)


def test_asin_matches_libm_and_clamps():
    s = np.concatenate([np.linspace(-1, 1, 100_001), [1.0 + 1e-15, -1.0 - 1e-15]])
    got = _core._testing.lane_function("asin", s, s)
    want = np.arcsin(np.clip(s, -1, 1).astype(LD))
    # sqrt(1 - s^2) and the division inside atan2 add their roundings: a few ulp, not 1.
    assert ulps(got, want).max() <= 6
    assert got[-2] == pytest.approx(np.pi / 2) and got[-1] == pytest.approx(-np.pi / 2)


# The kernel's bound, derived in cpp/src/engine/fast_math.h: 1.9e-16 absolute for cos and sin alike, with
# FMA or without (a SWARM_PORTABLE build has none); measured 1.65e-16 with FMA and 1.83e-16 without. The
# reference must resolve that: pi is taken in long double (4 atan 1, good to 1e-19), not as np.pi, whose
# 1.2e-16 error, times 2 u (up to 2), alone moved the old reference by up to 2.4e-16.
BOUND_SINCOS_2PI = 1.9e-16
PI_LD = 4 * np.arctan(LD(1))


@pytest.mark.parametrize("name, exact", [("cos_2pi", np.cos), ("sin_2pi", np.sin)])
def test_sincos_2pi_matches_libm_on_its_domain(name, exact):
    if np.finfo(LD).eps > 1e-18:
        pytest.skip("needs an extended long double: a double reference is itself off by up to 4e-16")
    # [-1/2, 1): uniforms in [0, 1) (the noise) and yaw / 2 pi in [-1/2, 1/2) (the heading frames).
    rng = np.random.default_rng(2)
    u = np.concatenate([rng.uniform(-0.5, 1, 300_000), np.arange(-4, 8) / 8, [1 - 2**-53, 2**-53, -2**-53]])
    got = _core._testing.lane_function(name, u, u)
    want = exact(2 * PI_LD * u.astype(LD))
    # Absolute, not relative: near its zeros the function is tiny and its relative error meaningless.
    assert np.abs(got.astype(LD) - want).max() <= BOUND_SINCOS_2PI
