import pickle

import numpy as np

from swarm_evolve.optim import ES, GASS, Population, make_member


def test_noise_is_the_documented_generator():
    pop = Population(np.zeros(7), 1.0, np.array([11, 12], dtype=np.uint64), np.array([1.0, -1.0]))
    expected = np.random.default_rng(np.random.SeedSequence(11)).standard_normal(7)
    np.testing.assert_array_equal(pop.noise(0), expected)
    np.testing.assert_array_equal(pop.noise(1), -np.random.default_rng(np.random.SeedSequence(12)).standard_normal(7))


def test_member_members_and_make_member_agree_bit_for_bit():
    center = np.linspace(-1, 1, 9)
    for sigma in (0.3, np.linspace(0.1, 0.9, 9)):
        opt_pop = Population(center, sigma, np.array([5, 5, 9], dtype=np.uint64), np.array([1.0, -1.0, 1.0]))
        x = opt_pop.members()
        assert x.shape == (3, 9) and x.dtype == np.float64
        for i in range(3):
            row = make_member(center, sigma, opt_pop.noise_seeds[i], opt_pop.signs[i])
            assert row.tobytes() == x[i].tobytes() == opt_pop.member(i).tobytes()


def test_mirrored_pairs_share_a_seed_with_opposite_signs():
    pop = ES(np.zeros(4), population=6, sigma=0.1, lr=0.01).ask(np.random.SeedSequence(0))
    assert len(pop) == 6
    np.testing.assert_array_equal(pop.noise_seeds[0::2], pop.noise_seeds[1::2])
    np.testing.assert_array_equal(pop.signs, [1, -1] * 3)
    x = pop.members()
    np.testing.assert_allclose(x[0::2] + x[1::2], 0.0, atol=1e-15)


def test_ask_is_a_pure_function_of_state_and_seed_sequence():
    opt = GASS(np.ones(5), population=8, sigma=0.5, lr=0.5)
    a = opt.ask(np.random.SeedSequence([7, 3]))
    b = opt.ask(np.random.SeedSequence([7, 3]))
    c = GASS(np.ones(5), population=8, sigma=0.5, lr=0.5).ask(np.random.SeedSequence([7, 3]))
    for other in (b, c):
        assert a.members().tobytes() == other.members().tobytes()
        np.testing.assert_array_equal(a.noise_seeds, other.noise_seeds)
    d = opt.ask(np.random.SeedSequence([7, 4]))
    assert not np.array_equal(a.noise_seeds, d.noise_seeds)
    assert len(np.unique(a.noise_seeds)) == 8  # iid sampling: every member has its own seed


def test_pickled_population_leaves_the_noise_cache_behind():
    pop = ES(np.zeros(1000), population=50, sigma=0.1, lr=0.01).ask(np.random.SeedSequence(0))
    small = len(pickle.dumps(pop))
    pop.members()
    assert len(pickle.dumps(pop)) == small
    assert pickle.loads(pickle.dumps(pop)).member(3).tobytes() == pop.member(3).tobytes()
