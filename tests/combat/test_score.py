"""Bases, the paper's score (combat_score) on a constructed end state, and determinism with weapons."""

from pathlib import Path

import numpy as np
import pytest

import swarm_evolve
from tests.combat.combat_helpers import entity, mission, replay_equal, shooter

SKIRMISH = Path(__file__).parent / "missions" / "skirmish.yaml"
RED_BASE = np.array([5000.0, 0.0, 0.0])
BLUE_BASE = np.array([0.0, 0.0, 0.0])


def attacker(x, z=10.0):
    return entity("blue", x, 0, z, motion="simple_aircraft", speed=25,
                  autonomy={"plugin": "waypoints", "mode": "enemy_base", "speed": 25, "glide_slope_deg": 0})


def test_base_hit_scores_50_and_removes_the_attacker(write_mission):
    tree = mission([attacker(4600)], duration=25, interactions=["base_collision"])
    result = swarm_evolve.Simulator(write_mission(tree)).run(record=True)
    blue, replay = result.teams["blue"], result.replay
    assert blue.base_hits == 1 and blue.losses == 1 and blue.survivors == 0
    assert blue.score == pytest.approx(50.0)
    assert replay["base_hit_agent"].tolist() == [0] and replay["base_hit_team"].tolist() == [1]
    frame = int(round(replay["base_hit_t"][0] / 0.1))
    assert replay["alive"][frame - 1, 0] and not replay["alive"][frame:, 0].any()
    assert np.linalg.norm(replay["pos"][frame, 0] - RED_BASE) <= 25.0 + 25 * 0.1


def test_score_formula_on_a_constructed_end_state(write_mission):
    # Blue: a gunner whose dispersion is tiny (p_hit ~ 1) kills a red quadcopter 30 m ahead, and an
    # aircraft hits the red base. Red: one survivor far from everything.
    tree = mission([
        shooter(dispersion_deg=1e-4),
        attacker(4600),
        entity("red", 30, 0, 100, min_spacing=0),
        entity("red", 3000, 800, 50),
    ], duration=25, interactions=["base_collision"], red_base=(5000, 0, 0))
    result = swarm_evolve.Simulator(write_mission(tree)).run(record=True)
    blue, red, replay = result.teams["blue"], result.teams["red"], result.replay
    assert (blue.kills, blue.base_hits, blue.survivors) == (1, 1, 1)
    assert (red.kills, red.base_hits, red.survivors, red.losses) == (0, 0, 1, 1)
    final, alive = replay["pos"][-1], replay["alive"][-1]
    assert alive.tolist() == [True, False, False, True]
    # J = 10 kills + 50 base hits - 1e-5 * sum over survivors of the distance to the enemy base.
    assert blue.score == pytest.approx(10 * 1 + 50 * 1 - 1e-5 * np.linalg.norm(final[0] - RED_BASE), abs=1e-12)
    assert red.score == pytest.approx(-1e-5 * np.linalg.norm(final[3] - BLUE_BASE), abs=1e-12)


def test_runs_with_weapons_are_deterministic():
    sim = swarm_evolve.Simulator(SKIRMISH)
    a = sim.run(seed=4, record=True)
    b = sim.run(seed=4, record=True)
    again = swarm_evolve.Simulator(SKIRMISH).run(seed=4, record=True)
    assert a.teams["red"].shots > 0 and a.teams["red"].kills > 0  # the weapons were exercised
    assert replay_equal(a.replay, b.replay) and replay_equal(a.replay, again.replay)
    assert a.teams == b.teams == again.teams
    other = sim.run(seed=5, record=True)
    assert not replay_equal(a.replay, other.replay)
