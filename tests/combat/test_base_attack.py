"""The paper's scenario end to end: an all-zero policy flies the attackers straight at the enemy base and
the defenders engage them."""

import numpy as np

import swarm_evolve
from tests.conftest import MISSIONS


def test_all_zero_policy_flies_straight_and_defenders_engage():
    sim = swarm_evolve.Simulator(MISSIONS / "base_attack.xml")
    info = sim.policies["attack"]
    assert info.layers == (102, 200, 200, 50, 3) and info.n_params == 71003 and info.teams == ("blue",)
    result = sim.run(policies={"blue": np.zeros(info.n_params, np.float32)}, record=True)
    replay = result.replay
    blue = replay["team"] == "blue"
    alive = replay["alive"][:, blue]
    yaw = np.degrees(np.abs(replay["att"][:, blue, 2])) * alive  # spawn heading 0 = straight at the red base (+x)
    # Attackers spawn as close as min_spacing = 5 m, inside avoidance's 10 m, so in the first seconds a
    # close pair swerves apart (by ~20 degrees); afterwards the held heading is flown straight.
    settled = replay["t"] >= 10.0
    assert yaw[settled].max() < 20.0
    assert yaw[~settled].max() < 45.0
    x_advance = replay["pos"][-1, blue, 0] - replay["pos"][0, blue, 0]
    assert np.median(x_advance[alive[-1]]) > 0.8 * 25.0 * 200  # 25 m/s for 200 s, most of it eastwards
    red = result.teams["red"]
    assert red.shots > 0 and red.kills > 0
    assert result.teams["blue"].losses >= red.kills


def test_untrained_policy_runs_every_mission():
    for path in sorted(MISSIONS.glob("*_small.xml")):
        result = swarm_evolve.Simulator(path).run(seed=2)
        assert result.steps > 0 and all(t.nonfinite == 0 for t in result.teams.values()), path


def test_default_mission_flies_plausible_6dof_trajectories():
    replay = swarm_evolve.Simulator(MISSIONS / "base_attack.xml").run(record=True).replay
    blue = replay["team"] == "blue"
    alive = replay["alive"][:, blue]
    speed = np.linalg.norm(replay["vel"][:, blue], axis=2)[alive]
    att = replay["att"][:, blue][alive]
    assert set(replay["kind"][blue]) == {"fixed_wing_6dof"}
    assert speed.min() > 15.0 and speed.max() < 60.0  # inside the flight envelope, no stall speed collapse
    assert np.degrees(np.abs(att[:, 0])).max() < 60.0 and np.degrees(np.abs(att[:, 1])).max() < 35.0
    # no teleporting: no live agent moves more than its top speed allows in one step
    steps = np.linalg.norm(np.diff(replay["pos"], axis=0), axis=2)[replay["alive"][1:]]
    assert steps.max() < 60.0 * 0.1
