"""Alliances, spawn waves and per-group statistics (issue #20): allies are neither gun targets nor enemy
observations and count as friends in the 102 observations; an agent of a later wave is neither alive nor
lost before it enters; every statistic is kept per entity group beside the team's."""

import numpy as np
import pytest

import swarm_evolve
from tests.combat.combat_helpers import entity, mission, shooter

TOUGH = {"plugin": "gun", "hit_points": 1e9}


def three_teams(entities, green_allies=("blue",), **kw):
    tree = mission(entities, **kw)
    tree["teams"].append({"name": "green", "base": [0, 5000, 0], "allies": list(green_allies)})
    return tree


def test_allies_are_not_gun_targets(write_mission):
    # The ally is nearer and dead ahead; only the enemy behind it draws fire.
    tree = three_teams([shooter(yaw_gain=0.0), entity("green", 40, 0, 100, min_spacing=0, weapon=TOUGH),
                        entity("red", 90, 0, 100, min_spacing=0, weapon=TOUGH)], duration=3)
    result = swarm_evolve.Simulator(write_mission(tree)).run(record=True)
    assert len(result.replay["shot_target"]) > 0 and set(result.replay["shot_target"]) == {2}
    # Without the alliance the nearer green agent is the target.
    tree = three_teams(tree["entities"], green_allies=(), duration=3)
    assert set(swarm_evolve.Simulator(write_mission(tree)).run(record=True).replay["shot_target"]) == {1}


def observation(write_mission, allies):
    observer = entity("blue", 0, 0, 100, motion="simple_aircraft", speed=25, min_spacing=0,
                      autonomy={"plugin": "external", "input": "commands"})
    tree = three_teams([observer, entity("green", 40, 0, 100, min_spacing=0),
                        entity("red", 90, 0, 100, min_spacing=0)], green_allies=allies)
    ep = swarm_evolve.Simulator(write_mission(tree)).episode()
    return ep.observe()[0]


def test_allies_count_as_friends_in_observations(write_mission):
    # docs/observations.md: friend slot 0 at 17 (distance at +3), enemy slots of 7 from 67, distances / 100 m.
    with_ally = observation(write_mission, ("blue",))
    assert with_ally[17 + 3] == pytest.approx(0.4)
    assert with_ally[67 + 3] == pytest.approx(0.9) and with_ally[67 + 7 + 3] == 0.0
    without = observation(write_mission, ())
    assert without[17 + 3] == 0.0
    assert without[67 + 3] == pytest.approx(0.4) and without[67 + 7 + 3] == pytest.approx(0.9)


def test_ally_bases_are_not_hit(write_mission):
    # A blue agent flies through the green base: a base hit only without the alliance.
    runner = entity("blue", -100, 5000, 10, motion="simple_aircraft", speed=25, min_spacing=0)
    for allies, hits in ((("blue",), 0), ((), 1)):
        tree = three_teams([runner], green_allies=allies, duration=10, interactions=["base_collision"])
        assert swarm_evolve.Simulator(write_mission(tree)).run().teams["blue"].base_hits == hits


def wave(write_mission, **kw):
    group = entity("red", 0, 300, 100, motion="simple_aircraft", speed=25, count=5, min_spacing=0,
                   enter_time=2.0, enter_rate=1.0, **kw)
    tree = mission([entity("blue", 0, 0, 100, motion="simple_aircraft", speed=25), group], duration=10,
                   end_conditions=("time_limit", "team_eliminated"))
    return swarm_evolve.Simulator(write_mission(tree))


def test_wave_enters_at_its_time_and_rate(write_mission):
    result = wave(write_mission).run(record=True)
    alive, t = result.replay["alive"][:, 1:], result.replay["t"]
    # Agent k enters at the start of the step at 2 + k s: it is alive in the frames after that step.
    entered = alive.sum(axis=1)
    expected = np.clip(np.floor(t - 2.1 + 1e-9) + 1, 0, 5)
    assert np.array_equal(entered, expected)
    # Not yet entered is neither alive nor lost: no losses, all five survive; team_eliminated waited.
    assert result.steps == 100
    red = result.teams["red"]
    assert red.losses == 0 and red.survivors == 5


def test_waiting_agents_are_not_targets(write_mission):
    tree = mission([shooter(yaw_gain=0.0), entity("red", 50, 0, 100, min_spacing=0, weapon=TOUGH, enter_time=5.0)],
                   duration=8)
    result = swarm_evolve.Simulator(write_mission(tree)).run(record=True)
    shots = result.replay["shot_t"]
    assert len(shots) > 0 and shots.min() > 5.0


def test_groups_have_their_own_statistics(write_mission):
    escort = shooter(dispersion_deg=1e-4)  # every shot hits
    escort["name"] = "escort"
    tree = mission([escort, entity("blue", -500, 0, 100, min_spacing=0), entity("red", 50, 0, 100, min_spacing=0)],
                   duration=3)
    result = swarm_evolve.Simulator(write_mission(tree)).run()
    assert list(result.groups) == ["escort", "blue.1", "red.0"]
    assert result.groups["escort"].kills == result.teams["blue"].kills == 1
    assert result.groups["blue.1"].shots == 0 and result.groups["blue.1"].survivors == 1
    assert result.groups["red.0"].losses == 1
    for stat in ("kills", "losses", "shots", "hits", "survivors"):
        assert getattr(result.teams["blue"], stat) == sum(getattr(result.groups[g], stat) for g in ("escort", "blue.1"))
    assert result.teams["blue"].score == pytest.approx(result.groups["escort"].score + result.groups["blue.1"].score)
    assert result.to_dict()["groups"]["escort"]["kills"] == 1


def test_replay_names_each_agents_group(write_mission, tmp_path):
    from swarm_evolve.viz.replay import load_replay

    result = wave(write_mission).run(record=True)
    path = tmp_path / "r.npz"
    result.save_replay(path)
    replay = load_replay(path)
    assert list(replay["group"]) == ["blue.0"] + ["red.0"] * 5
    assert list(replay["group_names"]) == ["blue.0", "red.0"]

