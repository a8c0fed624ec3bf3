"""The behaviour characterisations (optim/behaviour.py): `position`'s base frame and its values on a known
episode, and the counts BCs beside it."""

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

import swarm_evolve
from swarm_evolve.optim.behaviour import BEHAVIOURS, DEFAULT_BEHAVIOUR, base_frame, behaviour_matrix, episode_behaviour
from tests.engine.test_final_position import known_mission


def teams(*specs):
    return SimpleNamespace(teams=[SimpleNamespace(name=n, base=b, allies=a) for n, b, a in specs])


def test_position_is_the_default_and_has_progress_offset_then_the_counts():
    assert DEFAULT_BEHAVIOUR == "position"
    assert BEHAVIOURS["position"] == ("progress", "offset", "base_hits", "kills", "losses")


def test_the_frame_is_the_own_base_and_the_nearest_enemy_base():
    mission = teams(("blue", (0, 0, 0), ()), ("green", (100, 0, 0), ("blue",)), ("red", (0, 400, 0), ()),
                    ("black", (300, -300, 0), ()))
    frame = base_frame(mission, "blue")  # green is nearest but an ally (named on its side); red is at 400 m
    assert frame.origin == (0.0, 0.0) and frame.along == (0.0, 1.0) and frame.distance == 400.0
    assert frame.coordinates(0, 200) == (0.5, 0.0)
    assert frame.coordinates(-100, 400) == (1.0, 0.25)  # left of the line blue -> red (north) is west


def test_without_an_enemy_base_away_from_its_own_a_team_has_no_frame():
    allied = teams(("blue", (0, 0, 0), ("red",)), ("red", (500, 0, 0), ()))
    with pytest.raises(ValueError, match="behaviour 'position' needs an enemy base, and every other team is an ally "
                                         "of 'blue'"):
        base_frame(allied, "blue")
    stacked = teams(("blue", (0, 0, 0), ()), ("red", (0, 0, 300), ()))
    with pytest.raises(ValueError, match="team 'red''s base is at the same x y"):
        base_frame(stacked, "blue")


def test_the_bcs_of_a_known_episode(write_mission):
    """blue: agents end at x 4975 (removed at red's base) and 500, y 0 and 300 (a third, a wave not yet due,
    is not counted); its base is at x -5000 and red's at 5000, so D = 10 km. red: its one agent at (-500, -300), seen from
    its base at x 5000 looking west, where left is south."""
    path = write_mission(known_mission())
    mission = swarm_evolve.load_mission(path)
    result = swarm_evolve.Simulator(path).run()
    blue, red = (dataclasses.asdict(result.teams[t]) for t in ("blue", "red"))
    progress = ((4975 + 500) / 2 + 5000) / 10000
    np.testing.assert_allclose(episode_behaviour("position", blue, base_frame(mission, "blue")),
                               [progress, 0.015, 0.5, 0.0, 0.5], atol=1e-9)  # 1 base hit, 1 loss of 2 agents
    np.testing.assert_allclose(episode_behaviour("position", red, base_frame(mission, "red")),
                               [0.55, 0.03, 0.0, 0.0, 0.0], atol=1e-9)
    assert episode_behaviour("outcome", blue).tolist() == [0.5, 0.0, 0.5]
    sample = SimpleNamespace(stats=[{"blue": blue}, {"blue": dict(blue, final_x=-5000.0, final_y=0.0)}])
    rows = behaviour_matrix("position", [sample, None], "blue", base_frame(mission, "blue"))
    np.testing.assert_allclose(rows[0], [progress / 2, 0.0075, 0.5, 0.0, 0.5], atol=1e-9)  # the episodes' mean
    assert np.isnan(rows[1]).all()  # a skipped sample


def test_position_without_a_frame_is_an_error():
    with pytest.raises(ValueError, match="behaviour 'position' needs the team's base frame"):
        episode_behaviour("position", {"survivors": 1, "losses": 0, "final_x": 0.0, "final_y": 0.0})
