import numpy as np

from swarm_evolve.optim import CEM


def test_cem_update_matches_hand_computation():
    mu, sigma = np.array([0.0, 1.0]), np.array([1.0, 0.5])
    opt = CEM(mu, population=10, sigma=sigma, lr=0.5, elite_frac=0.3, extra_std=0.1)
    pop = opt.ask(np.random.SeedSequence(3))
    x = pop.members()
    fitness = np.array([5.0, 1.0, 9.0, 2.0, 9.0, 0.0, 3.0, 4.0, 8.0, 7.0])
    elites = x[[2, 4, 8]]  # the three best (the tie 9.0, 9.0 is kept in index order)
    opt.tell(pop, fitness)
    np.testing.assert_allclose(opt.mean, 0.5 * mu + 0.5 * elites.mean(axis=0), rtol=1e-13)
    np.testing.assert_allclose(opt.state.sigma, np.sqrt(0.5 * sigma**2 + 0.5 * elites.var(axis=0) + 0.01), rtol=1e-13)


def test_cem_extra_noise_and_floor_keep_sigma_from_collapsing():
    # A population whose elites are identical would give var(elites) = 0.
    opt = CEM(np.zeros(3), population=4, sigma=1.0, lr=1.0, elite_frac=0.25, extra_std=lambda k: 0.5 * 0.1**k,
              sigma_floor=1e-3)
    for k in range(6):
        pop = opt.ask(np.random.SeedSequence(k))
        opt.tell(pop, np.arange(4.0))
        expected = max(0.5 * 0.1**k, 1e-3)
        np.testing.assert_allclose(opt.state.sigma, expected, rtol=1e-12)


def test_cem_improves_the_sphere(sphere):
    opt = CEM(3.0 * np.ones(100), population=100, sigma=1.0, lr=0.5, extra_std=lambda k: 0.1 * 0.99**k)
    sphere(opt, 300)
    assert np.sum(opt.mean**2) < 1.0  # from 900
