"""Each agent draws from its own stream, keyed by (group, index in group)."""

import numpy as np

import swarm_evolve
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.yaml"


def spawn_positions(overrides):
    sim = swarm_evolve.Simulator(SMALL, overrides)
    replay = sim.run(seed=4, record=True, ).replay
    return replay["pos"][0], replay["team"]


def test_adding_agents_keeps_the_other_agents_draws():
    base, team = spawn_positions(["run.duration=1"])
    more, more_team = spawn_positions(["run.duration=1", "entities.blue.count=11"])
    # red's spawns do not depend on how many blue agents there are
    assert np.array_equal(base[team == "red"], more[more_team == "red"])
    # the first ten blue agents are where they were; the eleventh is new
    assert np.array_equal(base[team == "blue"], more[more_team == "blue"][:10])


def test_spawns_respect_the_box_and_spacing():
    sim = swarm_evolve.Simulator(MISSIONS / "base_attack.yaml", ["run.duration=1"])
    pos = sim.run(seed=9, record=True).replay["pos"][0]
    blue = pos[:50]
    assert (blue[:, 0] >= -1050).all() and (blue[:, 0] <= -950).all()
    assert (blue[:, 2] >= 180).all() and (blue[:, 2] <= 220).all()
    gaps = np.linalg.norm(pos[:, None] - pos[None], axis=-1) + np.eye(len(pos)) * 1e9
    assert gaps.min() >= 5.0
