"""The engine's final-position statistic (TeamStats::final_x..z): the mean position of a team's, and of each
entity group's, agents that entered, at the episode's end, a lost agent counted where it was removed (a
group none of whose agents entered yet: at its drawn spawn points); the same on every path that ends an
episode."""

import pytest

import swarm_evolve
from swarm_evolve.sim import STAT_NAMES, TeamResult
from tests.conftest import one_agent_mission


def aircraft(x, y, z, team="blue", heading=0.0, **extra):
    entity = {"team": team, "count": 1, "heading_deg": heading, "speed": 25,
              "spawn": {"x": [x, x], "y": [y, y], "z": [z, z]},
              "motion": {"plugin": "simple_aircraft"}, "autonomy": {"plugin": "straight"}}
    entity.update(extra)
    return entity


def known_mission() -> dict:
    """20 s at 25 m/s, level: blue's attacker hits red's base (x 5000, radius 25) at t 11.4 s from x 4690,
    so it stays at x 4975; blue's other agent flies east from x 0, y 300 to x 500; red's flies west from
    x 0, y -300 to x -500; blue's late wave (due at 100 s) waits at its spawn point."""
    tree = one_agent_mission()
    tree["run"]["duration"] = 20
    tree["entities"] = [aircraft(4690, 0, 0), aircraft(0, 300, 100), aircraft(0, -300, 60, team="red", heading=180),
                        aircraft(-1000, 0, 200, enter_time=100)]
    tree["interactions"] = [{"plugin": "base_collision"}]
    return tree


def position(stats) -> tuple:
    return stats.final_x, stats.final_y, stats.final_z


def test_stat_names_list_the_final_position_as_floats():
    assert STAT_NAMES[-3:] == ("final_x", "final_y", "final_z")
    types = {f.name: f.type for f in TeamResult.__dataclass_fields__.values()}
    assert types["final_x"] is float and types["score"] is float and types["kills"] is int


def test_final_positions_of_teams_and_groups_on_a_known_episode(write_mission):
    result = swarm_evolve.Simulator(write_mission(known_mission())).run()
    blue, red = result.teams["blue"], result.teams["red"]
    assert blue.base_hits == 1 and blue.losses == 1 and blue.survivors == 1  # the late wave is neither
    attacker, flier, _, late = result.groups.values()
    assert position(attacker) == pytest.approx((4975.0, 0.0, 0.0), abs=1e-6)  # where it was removed
    assert position(flier) == pytest.approx((500.0, 300.0, 100.0), abs=1e-6)
    assert position(late) == (-1000.0, 0.0, 200.0)  # none entered yet: at its spawn point
    assert position(blue) == pytest.approx(((4975 + 500) / 2, 150.0, 50.0), abs=1e-6)  # the late wave not counted
    assert position(red) == pytest.approx((-500.0, -300.0, 60.0), abs=1e-6)


def test_every_path_that_ends_an_episode_reports_the_same_positions(write_mission):
    sim = swarm_evolve.Simulator(write_mission(known_mission()))
    run = sim.run(seed=4)
    batched = sim.rollout([None, None], [4, 4])
    episode = sim.episode(seed=4)
    while not episode.done:
        episode.step()
    stepped = episode.result()
    for other in (batched[0], batched[1], stepped):
        assert other.teams == run.teams and other.groups == run.groups


def test_a_mid_episode_result_reports_the_positions_now(write_mission):
    episode = swarm_evolve.Simulator(write_mission(known_mission())).episode()
    for _ in range(40):  # 4 s
        episode.step()
    red = episode.result().teams["red"]
    assert position(red) == pytest.approx((-100.0, -300.0, 60.0), abs=1e-6)
