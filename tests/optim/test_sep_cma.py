import numpy as np
import pytest

pytest.importorskip("cma")

from swarm_evolve.optim import OPTIMIZERS, ExplicitPopulation, make_optimizer  # noqa: E402


def _build():
    return make_optimizer("sep_cma", 3.0 * np.ones(20), population=16, sigma=1.0, lr=1.0)


def test_registered_when_pycma_is_installed():
    assert "sep_cma" in OPTIMIZERS


def test_sep_cma_improves_the_sphere(sphere):
    opt = _build()
    pop = opt.ask(np.random.SeedSequence(0))
    assert isinstance(pop, ExplicitPopulation) and not pop.seeded
    assert pop.members().shape == (16, 20)
    sphere(opt, 200)
    assert np.sum(opt.mean**2) < 1e-2  # from 180


def test_sep_cma_ask_depends_only_on_state_and_seed_sequence():
    a, b = _build(), _build()
    seq = np.random.SeedSequence([1, 0])
    first = a.ask(seq).members()
    assert first.tobytes() == a.ask(seq).members().tobytes() == b.ask(seq).members().tobytes()
    assert first.tobytes() != a.ask(np.random.SeedSequence([1, 1])).members().tobytes()


def test_sep_cma_resume_is_unsupported():
    with pytest.raises(NotImplementedError, match="resume"):
        _build().state_dict()


def test_sep_cma_rejects_non_finite_fitness():
    opt = _build()
    pop = opt.ask(np.random.SeedSequence(0))
    with pytest.raises(ValueError, match="finite"):
        opt.tell(pop, np.full(16, np.nan))
