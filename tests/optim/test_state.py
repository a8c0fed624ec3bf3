import numpy as np
import pytest

from swarm_evolve.optim import make_optimizer

# One configuration per optimizer that exercises every piece of state (schedules, Adam, growth).
CASES = {
    "es": dict(sigma=lambda k: max(0.5 * 0.9**k, 0.01), lr=lambda k: 0.05 * 0.9**k, weight_decay=1e-3),
    "cem": dict(sigma=np.linspace(0.2, 1.0, 20), lr=0.7, extra_std=lambda k: 0.1 / (k + 1)),
    "gass": dict(sigma=0.5, lr=0.8, lr_decay=0.3, population_growth=0.4),
    "ga": dict(sigma=0.3, lr=0.25, candidates=2),  # its seed chains grow each generation
}


def _build(name):
    return make_optimizer(name, np.linspace(-2, 2, 20), population=12, **CASES[name])


def _continue(opt, start, count, run_seed=11):
    for k in range(start, start + count):
        pop = opt.ask(np.random.SeedSequence([run_seed, k]))
        opt.tell(pop, -np.sum(pop.members() ** 2, axis=1))


@pytest.mark.parametrize("name", sorted(CASES))
def test_checkpoint_round_trip_is_bit_exact(name, tmp_path):
    uninterrupted = _build(name)
    _continue(uninterrupted, 0, 5)
    path = tmp_path / "ckpt.npz"
    np.savez(path, **uninterrupted.state_dict())
    _continue(uninterrupted, 5, 5)

    resumed = _build(name)
    with np.load(path, allow_pickle=False) as ckpt:
        resumed.load_state_dict(ckpt)
    assert resumed.iteration == 5
    _continue(resumed, 5, 5)

    a, b = uninterrupted.state_dict(), resumed.state_dict()
    assert a.keys() == b.keys() and "iteration" in a
    for key in a:
        assert a[key].dtype == b[key].dtype and a[key].shape == b[key].shape, key
        assert a[key].tobytes() == b[key].tobytes(), key
    assert int(a["iteration"]) == 10
    seq = np.random.SeedSequence([11, 10])
    assert uninterrupted.ask(seq).members().tobytes() == resumed.ask(seq).members().tobytes()


def test_es_checkpoint_holds_adam_moments_and_counter():
    opt = _build("es")
    _continue(opt, 0, 3)
    d = opt.state_dict()
    assert set(d) == {"mean", "adam_m", "adam_v", "sigma", "iteration"}
    assert d["iteration"].dtype == np.int64 and d["iteration"].shape == ()
    assert np.any(d["adam_v"] > 0)


def test_state_dict_is_a_copy():
    opt = _build("gass")
    d = opt.state_dict()
    d["mean"][:] = 99.0
    assert not np.any(opt.mean == 99.0)


def test_mismatched_checkpoints_are_rejected():
    es, cem = _build("es"), _build("cem")
    with pytest.raises(ValueError, match="keys"):
        cem.load_state_dict(es.state_dict())
    d = es.state_dict()
    d["mean"] = d["mean"][:5]
    with pytest.raises(ValueError, match="mean"):
        es.load_state_dict(d)
    d = es.state_dict()
    d["iteration"] = d["iteration"].astype(np.float64)
    with pytest.raises(ValueError, match="iteration"):
        es.load_state_dict(d)
