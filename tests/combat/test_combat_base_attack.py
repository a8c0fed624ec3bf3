"""The paper's scenario end to end: an all-zero policy flies the attackers straight at the enemy base and
the defenders engage them."""

import numpy as np

import swarm
from tests.conftest import MISSIONS


def test_all_zero_policy_flies_straight_and_defenders_engage():
    sim = swarm.Simulator(MISSIONS / "base_attack.xml")
    info = sim.policies["attack"]
    assert info.layers == (102, 200, 200, 50, 3) and info.n_params == 71003 and info.teams == ("blue",)
    result = sim.run(policies={"blue": np.zeros(info.n_params, np.float32)}, record=True)
    replay = result.replay
    blue = replay["team"] == "blue"
    alive = replay["alive"][:, blue]
    yaw = replay["att"][:, blue, 2][alive]
    assert np.degrees(np.abs(yaw)).max() < 20.0  # spawn heading 0 = straight at the red base (+x)
    x_advance = replay["pos"][-1, blue, 0] - replay["pos"][0, blue, 0]
    assert np.median(x_advance[alive[-1]]) > 0.8 * 25.0 * 200  # 25 m/s for 200 s, most of it eastwards
    red = result.teams["red"]
    assert red.shots > 0 and red.kills > 0
    assert result.teams["blue"].losses >= red.kills


def test_untrained_policy_runs_every_mission():
    for path in sorted(MISSIONS.glob("*_small.xml")):
        result = swarm.Simulator(path).run(seed=2)
        assert result.steps > 0 and all(t.nonfinite == 0 for t in result.teams.values()), path
