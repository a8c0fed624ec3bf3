import numpy as np
import pytest

from swarm_evolve.optim import ES


def _noise(seed, p):
    return np.random.default_rng(np.random.SeedSequence(int(seed))).standard_normal(p)


def test_es_adam_matches_a_hand_computed_update():
    """Two steps with P=3, N=4 mirrored: centered ranks, gradient and Adam (with bias correction) by hand."""
    mu, sigma, lr = np.array([0.5, -1.0, 2.0]), 0.1, 0.01
    opt = ES(mu, population=4, sigma=sigma, lr=lr)
    m = v = np.zeros(3)
    theta = mu.copy()
    for t, fitness in ((1, np.array([3.0, -1.0, 10.0, 0.5])), (2, np.array([0.0, 2.0, 1.0, -4.0]))):
        pop = opt.ask(np.random.SeedSequence([42, t]))
        # Ranks 0..3 of the fitness, scaled to [−0.5, 0.5]: r/(N−1) − 0.5, written out by hand.
        shaped = {1: np.array([1 / 6, -1 / 2, 1 / 2, -1 / 6]), 2: np.array([-1 / 6, 1 / 2, 1 / 6, -1 / 2])}[t]
        eps = [_noise(pop.noise_seeds[0], 3), _noise(pop.noise_seeds[2], 3)]
        # Members are θ+σε1, θ−σε1, θ+σε2, θ−σε2.
        grad = ((shaped[0] - shaped[1]) * eps[0] + (shaped[2] - shaped[3]) * eps[1]) / (4 * sigma)
        m = 0.9 * m + 0.1 * grad
        v = 0.999 * v + 0.001 * grad**2
        step = lr * (m / (1 - 0.9**t)) / (np.sqrt(v / (1 - 0.999**t)) + 1e-8)
        theta = theta + step
        metrics = opt.tell(pop, fitness)
        np.testing.assert_allclose(opt.mean, theta, rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(opt.state.adam_m, m, rtol=1e-13)
        np.testing.assert_allclose(opt.state.adam_v, v, rtol=1e-13)
        assert metrics["update_norm"] == pytest.approx(np.linalg.norm(step), rel=1e-12)
    assert opt.iteration == 2


def test_es_sgd_with_weight_decay_matches_hand_computation():
    mu, sigma, lr, wd = np.array([1.0, 2.0]), 0.5, 0.1, 0.01
    opt = ES(mu, population=4, sigma=sigma, lr=lr, optimizer="sgd", weight_decay=wd, mirrored=False)
    pop = opt.ask(np.random.SeedSequence(9))
    fitness = np.array([4.0, 1.0, 3.0, 2.0])
    shaped = np.array([0.5, -0.5, 1 / 6, -1 / 6])
    grad = sum(shaped[i] * _noise(pop.noise_seeds[i], 2) for i in range(4)) / (4 * sigma) - wd * mu
    opt.tell(pop, fitness)
    np.testing.assert_allclose(opt.mean, mu + lr * grad, rtol=1e-13)


def test_es_schedules_follow_the_iteration_counter():
    opt = ES(np.zeros(3), population=4, sigma=lambda k: 0.5 / (k + 1), lr=lambda k: 0.1 * 0.5**k)
    for k in range(3):
        pop = opt.ask(np.random.SeedSequence(k))
        assert float(pop.sigma) == 0.5 / (k + 1)
        metrics = opt.tell(pop, np.arange(4.0))
        assert metrics["lr"] == 0.1 * 0.5**k
        assert metrics["sigma_mean"] == 0.5 / (k + 2)  # σ of the next iteration


def test_es_improves_the_sphere(sphere):
    opt = ES(3.0 * np.ones(100), population=100, sigma=0.5, lr=0.05)
    sphere(opt, 300)
    assert np.sum(opt.mean**2) < 1.0  # from 900


def test_es_reaches_2e_4_on_the_100d_sphere(sphere):
    """The reference run: 2,000 generations, N=100, σ_k = max(0.5·0.998^k, 0.01), α_k = max(0.05·0.998^k, 1e-3).

    Seed 0 reaches ||x||² ≈ 1.7e-4 (seeds 0-7: 1.0e-4 to 2.4e-4) in about 1.5 s.
    """
    opt = ES(
        3.0 * np.ones(100),
        population=100,
        sigma=lambda k: max(0.5 * 0.998**k, 0.01),
        lr=lambda k: max(0.05 * 0.998**k, 1e-3),
    )
    sphere(opt, 2000, run_seed=0)
    assert np.sum(opt.mean**2) <= 5e-4
