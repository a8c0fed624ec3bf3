"""NS-ES and NSR-ES (optim/novelty.py): novelty as the k-nearest mean distance, agents chosen in proportion
to it, a deceptive maze that reward alone cannot solve and novelty does, BCs from episode statistics,
and checkpoints that resume bit for bit."""

import numpy as np
import pytest

from swarm_evolve.evaluate import SampleResult
from swarm_evolve.optim import make_optimizer
from swarm_evolve.optim.behaviour import behaviour_matrix
from swarm_evolve.optim.novelty import novelty

START, TRAP, GOAL = np.array([1.0, 1.0]), np.array([2.0, 1.0]), np.array([9.0, 9.0])


def maze(members):
    """A deceptive maze-like toy: the final position is the parameters clipped to the box [0, 10]², and the
    reward is minus the distance to a trap beside the start, except 20 in the goal's disc of radius 1 at the
    far corner. Reward alone climbs into the trap; only leaving it finds the goal."""
    position = np.clip(members, 0.0, 10.0)
    reward = -np.linalg.norm(position - TRAP, axis=1)
    return np.where(np.linalg.norm(position - GOAL, axis=1) < 1.0, 20.0, reward), position


def run_maze(algo, iterations=300, **options):
    settings = dict(population=20, sigma=0.5, lr=0.3)
    if algo != "es":
        settings.update(agents=3, k=5, **options)
    opt = make_optimizer(algo, START, **settings)
    found, positions = None, []
    for k in range(iterations):
        pop = opt.ask(np.random.SeedSequence([0, k]))
        fitness, position = maze(pop.members())
        opt.tell(pop, fitness) if algo == "es" else opt.tell(pop, fitness, behaviour=position)
        positions.append(position)
        if found is None and fitness.max() >= 20.0:
            found = k
    return opt, found, np.concatenate(positions)


def test_novelty_is_the_mean_distance_to_the_k_nearest():
    archive = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 4.0], [10.0, 10.0]])
    b = np.array([[0.0, 0.0], [1.0, 0.0]])
    assert np.allclose(novelty(b, archive, 2), [(0 + 3) / 2, (1 + 2) / 2])
    assert np.allclose(novelty(b, archive[:1], 5), [0.0, 1.0])  # fewer entries than k: all of them
    assert np.array_equal(novelty(b, np.zeros((0, 2)), 3), [0.0, 0.0])


def test_reward_alone_stays_in_the_trap_and_novelty_finds_the_goal():
    es, es_found, _ = run_maze("es")
    assert es_found is None and np.linalg.norm(es.mean - TRAP) < 0.5
    _, ns_found, _ = run_maze("ns_es")
    assert ns_found is not None and ns_found < 300


def test_nsr_es_explores_beyond_where_reward_alone_goes():
    es, _, _ = run_maze("es")
    nsr, _, _ = run_maze("nsr_es")
    # ES's mean ends in the trap, 1 from the start; NSR-ES's agents (its archive) went much further.
    assert nsr.state.archive.shape == (300, 2)
    reach = np.max(np.linalg.norm(nsr.state.archive - START, axis=1))
    assert reach > 3 * np.linalg.norm(es.mean - START), reach


def test_the_agent_is_chosen_in_proportion_to_its_novelty():
    opt = make_optimizer("ns_es", np.zeros(2), population=4, sigma=0.1, lr=0.1, agents=3, k=1)
    # Every agent visited; novelties 1, 2 and 0 against an archive of the origin alone.
    opt.state.agent_steps[:] = 1
    opt.state.agent_bc = np.array([[1.0, 0.0], [0.0, 2.0], [0.0, 0.0]])
    opt.state.archive = np.zeros((1, 2))
    picks = np.bincount([opt.ask(np.random.SeedSequence(s)).agent for s in range(3000)], minlength=3) / 3000
    assert picks[2] == 0.0 and abs(picks[0] - 1 / 3) < 0.03 and abs(picks[1] - 2 / 3) < 0.03


def test_agents_are_first_visited_in_turn():
    opt = make_optimizer("nsr_es", START, population=4, sigma=0.5, lr=0.3, agents=3, k=5)
    agents = []
    for k in range(3):
        pop = opt.ask(np.random.SeedSequence(k))
        agents.append(pop.agent)
        fitness, position = maze(pop.members())
        opt.tell(pop, fitness, behaviour=position)
    assert agents == [0, 1, 2] and opt.state.archive.shape == (3, 2)


def test_a_skipped_pair_adds_nothing_and_bad_behaviour_is_refused():
    opt = make_optimizer("ns_es", START, population=4, sigma=0.5, lr=0.3, agents=2, k=5)
    pop = opt.ask(np.random.SeedSequence(0))
    fitness, position = maze(pop.members())
    with pytest.raises(ValueError, match="behaviour characterisation"):
        opt.tell(pop, fitness)
    with pytest.raises(ValueError, match=r"shape \(4, d\)"):
        opt.tell(pop, fitness, behaviour=position[:3])
    half = position.copy()
    half[0, 1] = np.nan
    with pytest.raises(ValueError, match="all NaN"):
        opt.tell(pop, fitness, behaviour=half)
    assert opt.iteration == 0
    position[2:] = np.nan  # the second mirrored pair skipped
    opt.tell(pop, fitness, behaviour=position)
    assert np.array_equal(opt.state.archive, position[:2].mean(axis=0)[None, :])


def test_checkpoint_round_trip_is_bit_exact(tmp_path):
    def generations(opt, start, count):
        for k in range(start, start + count):
            pop = opt.ask(np.random.SeedSequence([4, k]))
            fitness, position = maze(pop.members())
            opt.tell(pop, fitness, behaviour=position)

    def build():
        return make_optimizer("nsr_es", START, population=6, sigma=0.5, lr=0.3, agents=2, k=3)

    uninterrupted = build()
    generations(uninterrupted, 0, 5)
    np.savez(tmp_path / "ckpt.npz", **uninterrupted.state_dict())
    generations(uninterrupted, 5, 5)
    resumed = build()
    with np.load(tmp_path / "ckpt.npz", allow_pickle=False) as ckpt:
        resumed.load_state_dict(ckpt)
    generations(resumed, 5, 5)
    a, b = uninterrupted.state_dict(), resumed.state_dict()
    assert a.keys() == b.keys() and a["archive"].shape == (10, 2)
    for key in a:
        assert a[key].dtype == b[key].dtype and a[key].tobytes() == b[key].tobytes(), key


def test_the_outcome_behaviour_is_per_agent_counts_averaged_over_episodes():
    def team(base_hits, kills, losses, survivors):
        return {"score": 0.0, "base_hits": base_hits, "kills": kills, "losses": losses, "survivors": survivors}

    result = SampleResult(0, {"blue": [0.0, 0.0]},
                          [{"blue": team(2, 1, 1, 3)}, {"blue": team(0, 3, 4, 0)}])
    rows = behaviour_matrix("outcome", [result, None], "blue")
    assert np.allclose(rows[0], [(0.5 + 0.0) / 2, (0.25 + 0.75) / 2, (0.25 + 1.0) / 2])
    assert np.all(np.isnan(rows[1]))


@pytest.mark.parametrize("options, fragment", [(dict(behaviour="positions"), "behaviour must be one of"),
                                               (dict(agents=0), "agents"), (dict(k=0), "k must"),
                                               (dict(mirrored=False), "unknown option")])
def test_bad_options_are_refused(options, fragment):
    with pytest.raises(ValueError, match=fragment):
        make_optimizer("nsr_es", START, population=4, sigma=0.5, lr=0.3, **options)
