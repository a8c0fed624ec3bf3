"""The sense stage's spatial index against brute force: its cell walk, and the branch-free packed scan it
uses for small grids (`packed`), which must give the same neighbours."""

import numpy as np
import pytest

from swarm_evolve import _core


def brute_force(pos, team, k, sensor_range=0.0):
    n = len(pos)
    limit = sensor_range if sensor_range > 0 else np.inf
    allies = -np.ones((n, k), int)
    enemies = -np.ones((n, k), int)
    for i in range(n):
        d2 = np.sum((pos - pos[i]) ** 2, axis=1)
        order = sorted(range(n), key=lambda j: (d2[j], j))  # nearest first, ties to the lower index
        a = [j for j in order if j != i and team[j] == team[i] and d2[j] <= limit**2][:k]
        e = [j for j in order if team[j] != team[i] and d2[j] <= limit**2][:k]
        allies[i, : len(a)] = a
        enemies[i, : len(e)] = e
    return allies, enemies


def check(pos, team, k=5, sensor_range=0.0, packed=False):
    allies, enemies = _core._testing.k_nearest(pos, np.asarray(team, np.int32), k, sensor_range, packed)
    ref_allies, ref_enemies = brute_force(pos, team, k, sensor_range)
    np.testing.assert_array_equal(allies, ref_allies)
    np.testing.assert_array_equal(enemies, ref_enemies)


@pytest.mark.parametrize("packed", [False, True])
@pytest.mark.parametrize("seed", range(4))
def test_uniform_random_two_teams(seed, packed):
    rng = np.random.default_rng(seed)
    n = 300
    pos = rng.uniform([-1000, -1000, 0], [1000, 1000, 300], size=(n, 3))
    check(pos, rng.integers(0, 2, n), packed=packed)


@pytest.mark.parametrize("packed", [False, True])
def test_separated_clusters_three_teams(packed):
    # Teams far apart (enemy queries start outside the enemy grid) and one thin line abreast.
    rng = np.random.default_rng(7)
    blue = rng.uniform([-1050, -1000, 180], [-950, 1000, 220], size=(120, 3))
    red = rng.uniform([900, -500, 100], [1100, 500, 300], size=(40, 3))
    green = np.column_stack([np.zeros(30), np.linspace(-300, 300, 30), np.full(30, 50.0)])
    pos = np.vstack([blue, red, green])
    team = [0] * 120 + [1] * 40 + [2] * 30
    check(pos, team, packed=packed)
    if not packed:
        check(pos, team, k=16)


@pytest.mark.parametrize("packed", [False, True])
@pytest.mark.parametrize("sensor_range", [30.0, 150.0, 2500.0])
def test_sensor_range(sensor_range, packed):
    rng = np.random.default_rng(3)
    pos = rng.uniform([-500, -500, 0], [500, 500, 200], size=(200, 3))
    check(pos, rng.integers(0, 2, 200), sensor_range=sensor_range, packed=packed)


@pytest.mark.parametrize("packed", [False, True])
def test_ties_and_coincident_points(packed):
    # A lattice gives many equal distances; duplicates share a point (one cell of zero size).
    g = np.arange(6) * 10.0
    lattice = np.array([(x, y, 100.0) for x in g for y in g])
    pos = np.vstack([lattice, np.repeat([[500.0, 500.0, 50.0]], 8, axis=0)])
    team = [i % 2 for i in range(len(lattice))] + [0] * 4 + [1] * 4
    check(pos, team, packed=packed)


@pytest.mark.parametrize("packed", [False, True])
def test_few_agents_leave_slots_empty(packed):
    pos = np.array([[0, 0, 0], [10, 0, 0], [0, 20, 0]], float)
    allies, enemies = _core._testing.k_nearest(pos, np.array([0, 0, 1], np.int32), 5, 0.0, packed)
    assert allies[0].tolist() == [1, -1, -1, -1, -1]
    assert enemies[0].tolist() == [2, -1, -1, -1, -1]
    assert allies[2].tolist() == [-1] * 5
    assert enemies[2].tolist() == [0, 1, -1, -1, -1]
