"""Blockwise optimization: each block its own optimizer over one shared population of whole-vector members."""

import numpy as np
import pytest

from swarm_evolve.optim import CEM, ES, GASS, make_member
from swarm_evolve.optim.blockwise import Blockwise, BlockPopulation
from swarm_evolve.optim.population import make_noise

SS = np.random.SeedSequence


def mixed(weights=6, gains=3, population=8):
    # GASS's β as these tests were written for (its default before the N 300 grid of docs/tuning.md).
    return Blockwise([("w", ES(np.zeros(weights), population=population, sigma=0.1, lr=0.05)),
                      ("g", GASS(np.ones(gains), population=population, sigma=0.3, lr=0.5, beta=4.0, mirrored=True))])


def test_a_block_sees_its_slice_of_the_members_and_their_noise():
    opt = mixed()
    pop = opt.ask(SS(1))
    view = BlockPopulation(pop.center[6:], pop.sigma[6:], pop.noise_seeds, pop.signs, start=6)
    for i in range(len(pop)):
        whole = make_member(pop.center, pop.sigma, pop.noise_seeds[i], pop.signs[i])  # what a worker rebuilds
        assert np.array_equal(view.member(i), whole[6:])
        assert np.array_equal(view.noise(i), pop.signs[i] * make_noise(pop.noise_seeds[i], 9)[6:])
    assert np.array_equal(view.members(), pop.members()[:, 6:])
    weights = np.arange(len(pop), dtype=float)
    assert np.allclose(view.weighted_noise_sum(weights), weights @ pop.noise_matrix()[:, 6:], rtol=0, atol=1e-12)


def test_the_population_lays_the_blocks_sigmas_end_to_end():
    pop = mixed().ask(SS(2))
    assert np.array_equal(pop.sigma, [0.1] * 6 + [0.3] * 3) and len(pop) == 8


def test_one_block_is_its_optimizer_bit_for_bit():
    x0 = np.linspace(-1, 1, 7)
    for make in (lambda: ES(x0, population=6, sigma=0.1, lr=0.05),
                 lambda: CEM(x0, population=6, sigma=0.2, lr=0.5),
                 lambda: GASS(x0, population=6, sigma=0.2, lr=0.5)):
        alone, blocks = make(), Blockwise([("all", make())])
        for k in range(3):
            a, b = alone.ask(SS(k)), blocks.ask(SS(k))
            fa = -np.sum(a.members() ** 2, axis=1)
            assert np.array_equal(fa, -np.sum(b.members() ** 2, axis=1))
            alone.tell(a, fa)
            blocks.tell(b, fa)
        assert np.array_equal(alone.mean, blocks.mean)


def test_each_block_updates_by_its_own_rule_and_reports_it():
    opt = mixed()
    pop = opt.ask(SS(3))
    metrics = opt.tell(pop, -np.sum(pop.members() ** 2, axis=1))
    assert "w/grad_norm" in metrics and "g/var_capped" in metrics  # ES's and GASS's own metrics
    assert opt.parts[0][1].state.sigma.shape == () and opt.parts[1][1].state.sigma.shape == (3,)
    assert not np.array_equal(opt.parts[1][1].state.sigma, [0.3] * 3)  # GASS adapts its σ; ES keeps its own


def test_mixed_blocks_improve_a_mixed_objective():
    target = np.concatenate([np.full(6, 0.5), [2.0, 0.5, 1.5]])
    opt = mixed(population=20)

    def fitness(members):
        return -np.sum((members - target) ** 2, axis=1)

    start = fitness(opt.mean[None])[0]
    for k in range(60):
        pop = opt.ask(SS(k))
        opt.tell(pop, fitness(pop.members()))
    assert fitness(opt.mean[None])[0] > 0.2 * start  # at least 5x closer


def test_a_resumed_blockwise_run_is_bit_identical():
    def run(opt, ks):
        for k in ks:
            pop = opt.ask(SS(k))
            opt.tell(pop, -np.sum(pop.members() ** 2, axis=1))

    reference = mixed()
    run(reference, range(4))
    first = mixed()
    run(first, range(2))
    state = first.state_dict()
    assert sorted(state) == sorted(["w/mean", "w/adam_m", "w/adam_v", "w/sigma", "w/iteration",
                                    "g/mean", "g/sigma", "g/iteration"])
    resumed = mixed()
    resumed.load_state_dict(state)
    run(resumed, range(2, 4))
    assert np.array_equal(resumed.mean, reference.mean)
    assert all(np.array_equal(v, reference.state_dict()[k]) for k, v in resumed.state_dict().items())


def test_a_bad_state_loads_no_block():
    opt = mixed()
    state = opt.state_dict()
    state["g/sigma"] = np.zeros(5)
    before = opt.state_dict()
    with pytest.raises(ValueError, match="block 'g': state\\['sigma'\\] has shape"):
        opt.load_state_dict(state)
    assert all(np.array_equal(v, before[k]) for k, v in opt.state_dict().items())


@pytest.mark.parametrize("parts, fragment", [
    ([("a", ES(np.zeros(2), population=4, sigma=0.1, lr=0.1)), ("b", GASS(np.zeros(2), population=4, sigma=0.1,
                                                                          lr=0.1))],
     "blocks 'a' and 'b' differ in mirrored sampling"),
    ([("a", ES(np.zeros(2), population=4, sigma=0.1, lr=0.1)), ("b", ES(np.zeros(2), population=6, sigma=0.1,
                                                                        lr=0.1))],
     "different population sizes \\(a 4, b 6\\)"),
    ([("a", ES(np.zeros(2), population=4, sigma=0.1, lr=0.1)), ("a", ES(np.zeros(2), population=4, sigma=0.1,
                                                                        lr=0.1))],
     "block names repeat"),
])
def test_blocks_that_cannot_share_members_are_refused(parts, fragment):
    with pytest.raises(ValueError, match=fragment):
        Blockwise(parts)


def test_a_stale_population_is_refused():
    opt = mixed()
    pop = opt.ask(SS(0))
    opt.tell(pop, np.arange(8.0))
    with pytest.raises(ValueError, match="population does not match"):
        opt.tell(pop, np.arange(8.0))
