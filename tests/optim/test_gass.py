import numpy as np
import pytest
from numpy.polynomial.hermite_e import hermegauss

from swarm_evolve.optim import GASS
from swarm_evolve.optim import Population
from swarm_evolve.optim.gass import TMoments, gass_step, population_moments, solve_2x2


def exact_fisher(mu, var):
    """Cov[T(θ)] for θ ~ N(μ, σ²), T = (θ, θ²): the Fisher matrix in the natural parameters."""
    return np.array([[var, 2 * mu * var], [2 * mu * var, 4 * mu**2 * var + 2 * var**2]])


def closed_form(mu, var, alpha, b):
    """One exact GASS step with weights w(θ) = exp(b (θ−μ)/σ) and V = exact Fisher, no γ.

    Under the tilted measure ε ~ N(b, 1), so (1/η) E[w (T − E T)] = (σb, 2μσb + σ²b²); in standardized
    coordinates the step is δω = α (b, b²/2), giving σ'² = σ² / (1 − αb²), μ' = μ + σαb / (1 − αb²).
    """
    return mu + np.sqrt(var) * alpha * b / (1 - alpha * b * b), var / (1 - alpha * b * b)


def test_closed_form_is_the_papers_update_in_raw_coordinates():
    # Alg. 1 line 7 literally, in θ-space, with the exact Fisher and exact weighted moments.
    for mu, var, alpha, b in ((0.7, 0.09, 0.5, 0.5), (-3.0, 2.0, 0.3, -1.2)):
        sd = np.sqrt(var)
        omega = np.array([mu / var, -1 / (2 * var)])
        grad = np.array([sd * b, 2 * mu * sd * b + var * b * b])
        omega = omega + alpha * np.linalg.solve(exact_fisher(mu, var), grad)
        new_var = -1 / (2 * omega[1])
        np.testing.assert_allclose([omega[0] * new_var, new_var], closed_form(mu, var, alpha, b), rtol=1e-12)


def test_gass_step_with_exact_fisher_equals_the_closed_form():
    # Gauss-Hermite nodes as "samples" with quadrature weights: the weighted means of T are exact.
    nodes, qw = hermegauss(80)
    alpha, b = 0.5, 0.8
    fisher = np.tile(np.diag([1.0, 2.0]), (1, 1, 1))  # exact Fisher of N(0, 1) in ε-coordinates
    mu_e, var_e, capped = gass_step(TMoments.of_samples(nodes[:, None], qw * np.exp(b * nodes)), alpha, 0.0, 4.0, v=fisher)
    np.testing.assert_allclose([mu_e[0], var_e[0]], closed_form(0.0, 1.0, alpha, b), rtol=1e-12)
    assert capped == 0


def test_tell_approaches_the_closed_form_with_many_samples():
    mu, sd, alpha, b = np.array([0.5, -2.0, 3.0]), np.array([0.3, 1.0, 0.1]), 0.5, 0.5
    opt = GASS(mu, population=20000, sigma=sd, lr=alpha, shaping=np.exp)
    pop = opt.ask(np.random.SeedSequence(1))
    # J linear in parameter 0, so w = exp(J) = exp(b ε_0); the other parameters should not move in expectation.
    opt.tell(pop, b * pop.noise_matrix()[:, 0])
    want_mu, want_var = closed_form(mu[0], sd[0] ** 2, alpha, b)
    np.testing.assert_allclose((opt.mean - np.r_[want_mu, mu[1:]]) / sd, 0.0, atol=0.02)
    np.testing.assert_allclose(opt.state.sigma**2 / np.r_[want_var, sd[1:] ** 2], 1.0, atol=0.03)


def test_tell_equals_algorithm_1_in_raw_coordinates_with_the_sample_covariance():
    """Alg. 1 with eq. 8 computed literally on θ (per parameter, np.linalg.solve), γ = 0."""
    mu, sd, alpha = np.array([0.5, -0.2, 1.0]), np.array([0.3, 0.2, 0.5]), 0.4
    opt = GASS(mu, population=50, sigma=sd, lr=alpha, gamma=0.0, beta=3.0)
    pop = opt.ask(np.random.SeedSequence(5))
    theta = pop.members()
    fitness = -np.sum((theta - 1.0) ** 2, axis=1)
    ranks = np.argsort(np.argsort(fitness)) / 49 - 0.5  # no ties here
    w = np.exp(3.0 * ranks)
    n = theta.shape[0]
    expected_mu, expected_var = [], []
    for j in range(3):
        t = np.stack([theta[:, j], theta[:, j] ** 2], axis=1)
        v_hat = t.T @ t / (n - 1) - np.outer(t.sum(0), t.sum(0)) / (n * n - n)
        var = sd[j] ** 2
        omega = np.array([mu[j] / var, -1 / (2 * var)])
        grad = (w @ (t - [mu[j], var + mu[j] ** 2])) / w.sum()
        omega = omega + alpha * np.linalg.solve(v_hat, grad)
        expected_var.append(-1 / (2 * omega[1]))
        expected_mu.append(omega[0] * expected_var[-1])
    metrics = opt.tell(pop, fitness)
    assert metrics["var_capped"] == 0
    np.testing.assert_allclose(opt.mean, expected_mu, rtol=1e-8)
    np.testing.assert_allclose(opt.state.sigma**2, expected_var, rtol=1e-8)


def test_vectorized_2x2_solve_matches_numpy():
    rng = np.random.default_rng(0)
    v = rng.normal(size=(500, 2, 2)) + 3 * np.eye(2)
    r = rng.normal(size=(500, 2))
    want = np.stack([np.linalg.solve(v[j], r[j]) for j in range(500)])
    np.testing.assert_allclose(solve_2x2(v, r), want, rtol=1e-10, atol=1e-12)
    with pytest.raises(FloatingPointError, match="singular"):
        solve_2x2(np.zeros((1, 2, 2)), np.ones((1, 2)))


def test_covariance_is_the_sample_covariance_of_x_and_x_squared():
    x = np.random.default_rng(1).normal(size=(40, 6))
    v = TMoments.of_samples(x, np.ones(40)).covariance()
    for j in range(6):
        np.testing.assert_allclose(v[j], np.cov(np.stack([x[:, j], x[:, j] ** 2])), rtol=1e-10)


def test_variance_growth_is_capped_instead_of_flipping_omega2():
    # Weights that favour the tails push ω₂ toward 0; a huge lr would cross it without the cap.
    opt = GASS(np.zeros(4), population=200, sigma=1.0, lr=50.0, shaping=np.exp, max_var_ratio=4.0)
    pop = opt.ask(np.random.SeedSequence(2))
    metrics = opt.tell(pop, 2.0 * np.abs(pop.noise_matrix()).sum(axis=1))
    assert metrics["var_capped"] == 4
    np.testing.assert_allclose(opt.state.sigma, 2.0)


def test_schedules_grow_the_population_and_decay_the_step():
    opt = GASS(np.zeros(2), population=10, sigma=1.0, lr=0.8, lr_decay=0.6, population_growth=0.5, mirrored=True)
    for k in range(4):
        pop = opt.ask(np.random.SeedSequence(k))
        assert len(pop) == 2 * round(10 * (k + 1) ** 0.5 / 2)
        metrics = opt.tell(pop, -np.sum(pop.members() ** 2, axis=1))
        assert metrics["lr"] == pytest.approx(0.8 / (k + 1) ** 0.6)


def test_gass_improves_the_sphere(sphere):
    # β 8: strong selection suits the noise-free sphere (the default β 4 was tuned on the noisy base attack).
    opt = GASS(3.0 * np.ones(100), population=100, sigma=1.0, lr=1.0, beta=8.0)
    sphere(opt, 300)
    assert np.sum(opt.mean**2) < 1.0  # from 900


@pytest.mark.parametrize("mirrored", [False, True])
def test_streamed_moments_equal_the_noise_matrix_ones(mirrored):
    opt = GASS(np.zeros(7), population=12, sigma=0.3, lr=0.5, mirrored=mirrored)
    pop = opt.ask(np.random.SeedSequence(9))
    w = np.random.default_rng(3).uniform(0.5, 2.0, size=12)
    streamed = population_moments(pop, w)
    x, wn = pop.noise_matrix(), w / w.sum()
    want = [x.sum(0), (x**2).sum(0), (x**3).sum(0), (x**4).sum(0), wn @ x, wn @ x**2]
    got = [streamed.s1, streamed.s2, streamed.s3, streamed.s4, streamed.g1, streamed.g2]
    assert streamed.n == 12
    for g, e in zip(got, want):
        np.testing.assert_allclose(g, e, rtol=1e-12, atol=1e-12)


def test_tell_never_builds_the_noise_matrix(monkeypatch):
    def refuse(self):
        raise AssertionError("GASS built the (N, P) noise matrix")

    opt = GASS(np.zeros(50), population=10, sigma=0.1, lr=0.5, mirrored=True)
    pop = opt.ask(np.random.SeedSequence(0))
    fitness = -np.sum(pop.members() ** 2, axis=1)  # members() caches the matrix; drop it as a worker would see
    pop._noise = None
    monkeypatch.setattr(Population, "noise_matrix", refuse)
    opt.tell(pop, fitness)
