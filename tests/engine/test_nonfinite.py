"""A diverging agent is removed and counted; the episode, the others and the replay stay finite."""

import numpy as np

import swarm_evolve
from tests.conftest import one_agent_mission

# Inertias at the table's lower bound with one RK4 substep make the roll and pitch modes far too stiff
# for the step: a real, user-reachable divergence of the 6-DoF model.
STIFF = {"plugin": "fixed_wing_6dof", "Jx": 1e-6, "Jy": 1e-6, "Jz": 1e-6, "Jxz": 0, "substeps": 1, "max_h_lambda": 0}


def test_diverging_agents_are_removed_counted_and_reported(write_mission, tmp_path):
    tree = one_agent_mission(count=3, spawn={"x": [0, 100], "y": [0, 100], "z": [100, 100]}, motion=STIFF)
    tree["entities"].append(dict(one_agent_mission()["entities"][0], team="red",
                                 spawn={"x": [0, 0], "y": [500, 500], "z": [100, 100]}))
    path = write_mission(tree)
    result = swarm_evolve.Simulator(path).run(record=True)
    assert result.steps == 100  # the episode ran to its time limit
    assert result.teams["blue"].nonfinite == 3 and result.teams["blue"].losses == 3
    assert result.teams["red"].nonfinite == 0 and result.teams["red"].survivors == 1
    for key in ("pos", "vel", "att"):
        assert np.isfinite(result.replay[key]).all(), key
    from swarm_evolve.cli.run import main

    assert main([str(path)]) == 0


def test_summary_warns_about_removed_agents(write_mission, capsys):
    from swarm_evolve.cli.run import main

    tree = one_agent_mission(motion=STIFF)
    assert main([str(write_mission(tree))]) == 0
    assert "1 agent(s) removed because their state became non-finite" in capsys.readouterr().out
