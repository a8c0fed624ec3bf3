"""The Deep GA (optim/ga.py): seed-chain genomes rebuilt bit for bit, truncation selection, elitism with
re-evaluation, the sphere solved and bad checkpoints refused (the bit-exact round trip: test_state.py)."""

import numpy as np
import pytest

from swarm_evolve.evaluate import ChainMember, population_distribution, population_members
from swarm_evolve.evaluate.chain_cache import ChainCache
from swarm_evolve.evaluate.context import EvaluationContext
from swarm_evolve.optim import GA, ChainPopulation, make_chain_member, make_noise, make_optimizer
from tests.optim.conftest import sphere_fitness


def _ga(dim=10, **options):
    settings = dict(population=20, sigma=0.1, lr=0.2, candidates=3)
    settings.update(options)
    return make_optimizer("ga", np.full(dim, 3.0), **settings)


def _generations(opt, start, count, run_seed=5):
    for k in range(start, start + count):
        pop = opt.ask(np.random.SeedSequence([run_seed, k]))
        opt.tell(pop, sphere_fitness(pop.members()))


def test_a_genome_is_its_origin_plus_one_mutation_per_seed():
    origin = np.linspace(-1, 1, 7)
    theta = make_chain_member(origin, 0.3, (11, 4))
    assert np.array_equal(theta, origin + 0.3 * make_noise(11, 7) + 0.3 * make_noise(4, 7))
    assert np.array_equal(make_chain_member(origin, 0.3, ()), origin)


def test_generation_zero_is_the_origin_and_its_mutations():
    opt = _ga()
    pop = opt.ask(np.random.SeedSequence(1))
    assert isinstance(pop, ChainPopulation) and len(pop) == 20
    assert pop.chains[0] == () and all(len(c) == 1 for c in pop.chains[1:])
    assert np.array_equal(pop.member(0), np.full(10, 3.0))
    assert opt.ask(np.random.SeedSequence(1)).chains == pop.chains  # ask is a pure function


def test_children_extend_the_truncated_parents_and_the_elites_are_re_evaluated():
    opt = _ga()
    pop = opt.ask(np.random.SeedSequence(1))
    f = sphere_fitness(pop.members())
    opt.tell(pop, f)
    best = [pop.chains[i] for i in np.argsort(-f, kind="stable")]
    nxt = opt.ask(np.random.SeedSequence(2))
    # The candidates: the elite (generation 0's only candidate, the origin) and the 2 best of the rest.
    assert nxt.chains[0] == () and nxt.chains[1:3] == tuple(c for c in best if c != ())[:2]
    parents = set(best[:4])  # T = round(0.2 · 20)
    assert all(c[:-1] in parents and len(c) == len(c[:-1]) + 1 for c in nxt.chains[3:])
    # The elite is only replaced by a candidate whose fitness held up on the new generation's evaluation.
    fitness = np.zeros(20)
    fitness[2] = 1.0   # a candidate re-evaluated best
    fitness[10] = 5.0  # a child better still, but not yet re-evaluated
    opt.tell(nxt, fitness)
    assert np.array_equal(opt.mean, nxt.member(2))
    after = opt.ask(np.random.SeedSequence(3))
    assert after.chains[0] == nxt.chains[2] and nxt.chains[10] in after.chains[:3]


def test_the_sphere_is_solved():
    opt = _ga(dim=10, population=50, sigma=0.3, lr=0.1, candidates=5)
    start = float(np.sum(opt.mean**2))
    _generations(opt, 0, 60)
    assert start == 90.0 and float(np.sum(opt.mean**2)) < 0.5


def test_the_workers_rebuild_the_members_the_optimizer_scores():
    opt = _ga()
    _generations(opt, 0, 3)
    pop = opt.ask(np.random.SeedSequence(9))
    members = population_members(pop)
    assert all(isinstance(m, ChainMember) for m in members)
    context = EvaluationContext.__new__(EvaluationContext)  # no mission: the sphere's 10 parameters
    context.distributions = {"blue": population_distribution(pop)}
    context._chains = {"blue": ChainCache()}
    for _ in range(2):  # decoded, then from the worker's cache (evaluate/chain_cache.py)
        for i, member in enumerate(members):
            assert context.vector("blue", member).tobytes() == pop.member(i).tobytes()


def test_a_checkpoint_that_is_not_chains_is_refused_and_leaves_the_state():
    opt = _ga()
    _generations(opt, 0, 2)
    before = opt.state_dict()
    bad = dict(before, parent_lengths=before["parent_lengths"] + 99)
    with pytest.raises(ValueError, match="seed chains"):
        opt.load_state_dict(bad)
    assert all(before[k].tobytes() == v.tobytes() for k, v in opt.state_dict().items())


def test_a_stale_population_is_refused():
    opt = _ga()
    old = opt.ask(np.random.SeedSequence(1))
    opt.tell(old, sphere_fitness(old.members()))
    with pytest.raises(ValueError, match="latest ask"):
        opt.tell(old, sphere_fitness(old.members()))


@pytest.mark.parametrize("options, fragment", [(dict(lr=1.5), "truncation fraction"),
                                               (dict(candidates=0), "candidates"),
                                               (dict(sigma=-1.0), "sigma"),
                                               (dict(elite=3), "unknown option")])
def test_bad_options_are_refused(options, fragment):
    with pytest.raises(ValueError, match=fragment):
        _ga(**options)


def test_the_candidates_leave_room_for_children():
    opt = GA(np.zeros(3), population=2, sigma=0.1, lr=1.0, candidates=10)
    assert opt.n_candidates == 1 and len(opt.ask(np.random.SeedSequence(0)).chains[1]) == 1
