import numpy as np
import pytest

from swarm_evolve.optim import centered_ranks, exp_centered_ranks


def test_range_and_endpoints():
    rng = np.random.default_rng(1)
    f = rng.normal(size=101)
    r = centered_ranks(f)
    assert r.min() == -0.5 and r.max() == 0.5
    assert r[np.argmin(f)] == -0.5 and r[np.argmax(f)] == 0.5
    assert abs(r.sum()) < 1e-12
    # Ranks are evenly spaced: sorted values step by 1/(N−1).
    np.testing.assert_allclose(np.diff(np.sort(r)), 1.0 / 100)


def test_known_values():
    np.testing.assert_allclose(centered_ranks([3.0, -1.0, 10.0, 0.5]), [1 / 6, -0.5, 0.5, -1 / 6])


def test_ties_share_the_average_rank():
    r = centered_ranks([1.0, 5.0, 5.0, 0.0, 5.0])
    # Sorted: 0 (rank 0), 1 (rank 1), three 5s (ranks 2, 3, 4 → 3 each); scaled by 1/4 and shifted.
    np.testing.assert_allclose(r, [1 / 4 - 0.5, 3 / 4 - 0.5, 3 / 4 - 0.5, -0.5, 3 / 4 - 0.5])
    assert np.all(centered_ranks(np.full(6, 2.0)) == 0.0)


def test_permutation_equivariance_with_ties():
    rng = np.random.default_rng(2)
    f = rng.integers(0, 5, size=40).astype(float)  # many ties
    r = centered_ranks(f)
    for _ in range(5):
        perm = rng.permutation(f.size)
        np.testing.assert_array_equal(centered_ranks(f[perm]), r[perm])


def test_monotone_transform_invariance():
    f = np.random.default_rng(3).normal(size=30)
    np.testing.assert_array_equal(centered_ranks(f), centered_ranks(np.exp(3 * f) - 7))


def test_non_finite_rejected():
    with pytest.raises(ValueError, match="finite"):
        centered_ranks([1.0, np.nan, 2.0])


def test_exp_shaping_positive_nondecreasing_bounded():
    f = np.random.default_rng(4).normal(size=50)
    w = exp_centered_ranks(f, beta=6.0)
    order = np.argsort(f)
    assert np.all(w > 0)
    assert np.all(np.diff(w[order]) >= 0)
    np.testing.assert_allclose([w.min(), w.max()], [np.exp(-3.0), np.exp(3.0)])
    with pytest.raises(ValueError, match="beta"):
        exp_centered_ranks(f, beta=0.0)
