"""A worker's cache of decoded GA genomes (evaluate/chain_cache.py): the bits of decoding from θ_0, one
noise draw for a child whose parent it holds, a bounded size, and nothing kept across distributions."""

import numpy as np
import pytest

import swarm_evolve.optim.population as population
from swarm_evolve.evaluate.chain_cache import ChainCache
from swarm_evolve.optim import make_chain_member, make_optimizer
from tests.optim.conftest import sphere_fitness


@pytest.fixture
def draws(monkeypatch):
    """Counts the noise vectors drawn by make_chain_member."""
    counted = []
    real = population.make_noise

    def counting(seed, size):
        counted.append(seed)
        return real(seed, size)

    monkeypatch.setattr(population, "make_noise", counting)
    return counted


def _generations(count, dim=30, population_size=16):
    """The chains and the distribution of `count` generations of a GA on the sphere."""
    opt = make_optimizer("ga", np.full(dim, 2.0), population=population_size, sigma=0.1, lr=0.25, candidates=2)
    out = []
    for k in range(count):
        pop = opt.ask(np.random.SeedSequence([7, k]))
        out.append(pop)
        opt.tell(pop, sphere_fitness(pop.members()))
    return out


def test_cached_members_have_the_bits_of_decoding_from_the_origin_and_cost_one_draw(draws):
    generations = _generations(12)
    expected = [[make_chain_member(pop.center, pop.sigma, chain) for chain in pop.chains] for pop in generations]
    assert max(len(c) for c in generations[-1].chains) > 6  # old genomes: a decode from θ_0 would cost many draws
    cache, previous = ChainCache(), None
    for pop, reference in zip(generations, expected):
        draws.clear()
        for chain, theta in zip(pop.chains, reference):
            assert np.array_equal(cache.member(pop.center, pop.sigma, chain), theta)
        # A kept candidate was decoded the generation before (no draw); a child is such a member plus one
        # seed (one draw), however old its chain.
        seen = set(previous.chains) if pop is not generations[0] else {()}
        assert len(draws) == sum(1 for chain in pop.chains if chain not in seen)
        previous = pop


def test_with_two_workers_a_child_costs_about_one_draw_however_old(draws):
    # Members dealt at random to two workers, as a LocalPool's chunks are: a worker holds a given parent
    # only about half the time, and then decodes it from an older ancestor and keeps it for its siblings.
    generations = _generations(40, dim=8)
    expected = [[make_chain_member(pop.center, pop.sigma, chain) for chain in pop.chains] for pop in generations]
    # Each keeps about 3 generations of its share (8 genomes a generation), as BUDGET_BYTES does at N 300.
    caches, deal = [ChainCache(24 * 8 * 8), ChainCache(24 * 8 * 8)], np.random.default_rng(4)
    for k, (pop, reference) in enumerate(zip(generations, expected)):
        if k == 30:
            draws.clear()
        for chain, theta in zip(pop.chains, reference):
            assert np.array_equal(caches[deal.integers(2)].member(pop.center, pop.sigma, chain), theta)
    late = [len(chain) for pop in generations[30:] for chain in pop.chains]
    # From θ_0 the last 10 generations would cost their chains' lengths, over 20 draws a member; from the
    # cache 1.3 (1.95 when a worker keeps only the genomes it was asked for, not their parents).
    assert np.mean(late) > 20 and len(draws) < 1.6 * len(late)


def test_the_budget_bounds_the_cache_and_an_evicted_ancestor_is_decoded_again():
    generations = _generations(8, dim=10)
    vector_bytes = generations[0].center.nbytes
    cache = ChainCache(budget_bytes=3 * vector_bytes)
    for pop in generations:
        for chain in pop.chains:
            assert np.array_equal(cache.member(pop.center, pop.sigma, chain),
                                  make_chain_member(pop.center, pop.sigma, chain))
            assert len(cache) <= 3


def test_a_new_distribution_empties_the_cache():
    centre, sigma = np.zeros(5), np.full(5, 0.5)
    cache = ChainCache()
    cache.member(centre, sigma, (3, 4))
    assert len(cache) == 2  # the genome and its parent
    cache.member(centre.copy(), sigma.copy(), (3, 4, 5))  # the same distribution, published again
    assert len(cache) == 3
    moved = centre + 1.0
    theta = cache.member(moved, sigma, (3, 4))
    assert np.array_equal(theta, make_chain_member(moved, sigma, (3, 4))) and len(cache) == 2


def test_members_are_read_only_and_the_empty_chain_is_the_centre():
    centre = np.arange(4.0)
    cache = ChainCache()
    theta = cache.member(centre, np.ones(4), (9,))
    with pytest.raises(ValueError):
        theta[0] = 1.0
    assert np.array_equal(cache.member(centre, np.ones(4), ()), centre) and len(cache) == 1
