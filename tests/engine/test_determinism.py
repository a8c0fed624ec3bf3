"""An episode is a pure function of (mission, parameters, seed)."""

import numpy as np

import swarm
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.xml"


def test_same_seed_same_bits():
    a = swarm.Simulator(SMALL).run(seed=5, record=True)
    b = swarm.Simulator(SMALL).run(seed=5, record=True)
    assert a.teams == b.teams
    for key, value in a.replay.items():
        assert np.array_equal(value, b.replay[key]), key


def test_reusing_a_simulator_does_not_leak_state():
    sim = swarm.Simulator(SMALL)
    first = sim.run(seed=5, record=True)
    sim.run(seed=6)
    again = sim.run(seed=5, record=True)
    assert first.teams == again.teams
    assert np.array_equal(first.replay["pos"], again.replay["pos"])


def test_different_seeds_differ():
    sim = swarm.Simulator(SMALL)
    a = sim.run(seed=1, record=True)
    b = sim.run(seed=2, record=True)
    assert not np.array_equal(a.replay["pos"][0], b.replay["pos"][0])


def test_default_seed_is_the_missions():
    sim = swarm.Simulator(SMALL)
    assert sim.run().seed == sim.mission.run.seed == 1
    assert sim.run().teams == sim.run(seed=1).teams


def test_golden_score():
    """Pins one episode's outcome; a change here is a change in simulated behaviour and must be deliberate."""
    result = swarm.Simulator(MISSIONS / "team_match_small.xml").run(seed=7)
    summary = {name: (t.kills, t.losses, t.base_hits, t.midair_collisions, t.ground_collisions, t.shots, t.hits)
               for name, t in result.teams.items()}
    assert (result.steps, summary) == GOLDEN_TEAM_MATCH_SMALL_SEED_7
    assert round(result.teams["blue"].score, 9) == GOLDEN_BLUE_SCORE


GOLDEN_TEAM_MATCH_SMALL_SEED_7 = (600, {"blue": (3, 2, 0, 0, 0, 5, 3), "red": (2, 4, 1, 0, 0, 2, 2)})
GOLDEN_BLUE_SCORE = 29.913248972
