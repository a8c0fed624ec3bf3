import numpy as np
import pytest

from swarm_evolve.optim import CEM, ES, GASS, OPTIMIZERS, make_optimizer

X0 = np.zeros(5)


@pytest.mark.parametrize(
    "name, kwargs, param",
    [
        ("es", dict(population=1), "population"),
        ("gass", dict(population=0), "population"),
        ("cem", dict(population=2.5), "population"),
        ("es", dict(population=True), "population"),
        ("es", dict(population=7), "even"),  # mirrored by default
        ("gass", dict(population=7, mirrored=True), "even"),
        ("es", dict(sigma=0.0), "sigma"),
        ("cem", dict(sigma=-1.0), "sigma"),
        ("gass", dict(sigma=np.nan), "sigma"),
        ("es", dict(sigma=lambda k: 0.0), "sigma"),
        ("cem", dict(sigma=np.ones(4)), "sigma"),
        ("gass", dict(sigma=np.array([1.0, 1.0, 0.0, 1.0, 1.0])), "sigma"),
        ("es", dict(lr=0.0), "lr"),
        ("gass", dict(lr=-0.1), "lr"),
        ("es", dict(lr=np.inf), "lr"),
        ("es", dict(lr="0.1"), "lr"),
        ("cem", dict(lr=1.5), "lr"),
        ("cem", dict(elite_frac=0.0), "elite_frac"),
        ("cem", dict(elite_frac=1.2), "elite_frac"),
        ("cem", dict(extra_std=-0.1), "extra_std"),
        ("es", dict(weight_decay=-1.0), "weight_decay"),
        ("es", dict(optimizer="rmsprop"), "optimizer"),
        ("gass", dict(gamma=-1e-8), "gamma"),
        ("gass", dict(max_var_ratio=1.0), "max_var_ratio"),
        ("gass", dict(lr_decay=-0.5), "lr_decay"),
        ("gass", dict(population_growth=np.nan), "population_growth"),
        ("gass", dict(beta=2.0, shaping=np.exp), "shaping"),
        ("es", dict(mirrored="yes"), "mirrored"),
        ("es", dict(sigmaa=0.1), "sigmaa"),
        ("gass", dict(elite_frac=0.2), "elite_frac"),
    ],
)
def test_bad_hyperparameters_raise_value_error_naming_the_parameter(name, kwargs, param):
    args = dict(population=10, sigma=0.1, lr=0.5) | kwargs
    with pytest.raises(ValueError, match=param):
        make_optimizer(name, X0, **args)
    with pytest.raises(ValueError, match=param):
        OPTIMIZERS[name](X0, **args)


@pytest.mark.parametrize("x0", [np.zeros((2, 3)), np.zeros(0), np.array(["a", "b"]), [1.0, np.nan], [True, False], 3.0])
def test_bad_x0(x0):
    with pytest.raises(ValueError, match="x0"):
        ES(x0, population=4, sigma=0.1, lr=0.1)


def test_unknown_optimizer_name():
    with pytest.raises(ValueError, match="unknown optimizer 'adam'"):
        make_optimizer("adam", X0, population=4, sigma=0.1, lr=0.1)


def test_unknown_option_message_lists_valid_options():
    with pytest.raises(ValueError, match="weight_decay"):
        ES(X0, population=4, sigma=0.1, lr=0.1, wieght_decay=0.1)


@pytest.mark.parametrize("cls", [ES, CEM, GASS])
def test_non_finite_fitness_raises(cls):
    opt = cls(X0, population=4, sigma=0.1, lr=0.5)
    pop = opt.ask(np.random.SeedSequence(0))
    for bad in (np.nan, np.inf, -np.inf):
        with pytest.raises(ValueError, match="finite"):
            opt.tell(pop, np.array([0.0, 1.0, bad, 2.0]))
    assert opt.iteration == 0  # a rejected tell leaves the state untouched


def test_wrong_length_and_stale_population_raise():
    opt = GASS(X0, population=4, sigma=0.1, lr=0.5)
    pop = opt.ask(np.random.SeedSequence(0))
    with pytest.raises(ValueError, match="3 entries"):
        opt.tell(pop, np.zeros(3))
    opt.tell(pop, np.arange(4.0))
    with pytest.raises(ValueError, match="latest ask"):
        opt.tell(pop, np.arange(4.0))


def test_schedule_going_bad_mid_run_raises():
    opt = ES(X0, population=4, sigma=0.1, lr=lambda k: 0.1 - 0.05 * k)
    for k in range(2):
        opt.tell(opt.ask(np.random.SeedSequence(k)), np.arange(4.0))
    with pytest.raises(ValueError, match="lr"):
        opt.tell(opt.ask(np.random.SeedSequence(2)), np.arange(4.0))


def test_ask_needs_a_seed_sequence():
    with pytest.raises(TypeError, match="SeedSequence"):
        ES(X0, population=4, sigma=0.1, lr=0.1).ask(123)
