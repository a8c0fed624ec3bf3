"""The Scene both renderers draw: which frames, fixed axes, and when each event shows."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_evolve.viz import ReplayError, validate_replay
from swarm_evolve.viz.scene import altitude_colours, build_scene, fit_view, frame_rows, make_layout, nice_ticks


@pytest.mark.parametrize("T, every, expected", [(50, 1, 50), (50, 3, 17), (50, 50, 1), (50, 80, 1), (1, 1, 1)])
def test_frame_count_is_ceil_of_steps_over_stride(T, every, expected):
    rows = frame_rows(T, every)
    assert len(rows) == expected
    assert rows[0] == 0 and np.all(np.diff(rows) == every)


def test_extents_hold_every_live_position_and_base(replay):
    data = validate_replay(replay)
    scene = build_scene(data)
    pos = data["pos"][data["alive"]]
    for axis, (low, high) in enumerate((scene.x_range, scene.y_range, scene.z_range)):
        assert low < pos[:, axis].min() and pos[:, axis].max() < high
        if axis < 2:
            edges = data["team_base"][:, axis, None] + np.outer(data["team_base_radius"], [-1, 1])
            assert low < edges.min() and edges.max() < high
    assert scene.z_range[0] < 0.0  # the ground is always in the side view


def test_view_fits_both_panels_with_equal_xy_scale(replay):
    scene = build_scene(validate_replay(replay))
    layout = make_layout(800, 600)
    view = fit_view(scene, layout)
    corners = [view.top(layout, x, y) for x in scene.x_range for y in scene.y_range]
    xs, ys = zip(*corners)
    top = layout.top
    assert min(xs) >= top.x - 1e-6 and max(xs) <= top.x + top.w + 1e-6
    assert min(ys) >= top.y - 1e-6 and max(ys) <= top.y + top.h + 1e-6
    # The side view shares the top view's x mapping: a column of pixels is one x in both views.
    assert view.side(layout, 123.0, 50.0)[0] == pytest.approx(view.top(layout, 123.0, 0.0)[0])
    assert view.side(layout, 0.0, scene.z_range[0])[1] == pytest.approx(layout.side.y + layout.side.h)


def test_events_appear_at_their_frame_and_not_before(replay):
    data = validate_replay(replay)
    for every in (1, 4):
        scene = build_scene(data, every)
        assert np.all(scene.t[scene.kills.first] >= data["kill_t"] - 1e-9)
        assert np.all(scene.t[scene.kills.first - 1] < data["kill_t"])
        assert np.all(scene.shots.last > scene.shots.first)
    # A shot is drawn from where the shooter was to where the target was at that moment.
    scene = build_scene(data)
    row = np.searchsorted(data["t"], data["shot_t"][0])
    np.testing.assert_allclose(scene.shots.a[0], data["pos"][row, data["shot_shooter"][0]])
    np.testing.assert_allclose(scene.shots.b[0], data["pos"][row, data["shot_target"][0]])


def test_live_counts_follow_alive(replay):
    data = validate_replay(replay)
    scene = build_scene(data)
    assert scene.counts(0).tolist() == [3, 3]
    assert scene.counts(scene.n_frames - 1).tolist() == [3, 1]


def test_non_finite_positions_of_removed_agents_are_not_drawn(replay):
    replay["alive"][10:, 0] = False
    replay["pos"][10:, 0] = np.nan
    scene = build_scene(validate_replay(replay))
    assert not scene.alive[10:, 0].any() and scene.alive[:10, 0].all()
    assert np.isfinite(scene.pos).all() and np.isfinite(scene.x_range).all()


def test_non_finite_positions_of_live_agents_or_bases_are_errors(replay):
    bad = {k: v.copy() for k, v in replay.items()}
    bad["pos"][10:, 0] = np.nan
    with pytest.raises(ReplayError, match="'pos' holds NaN or infinite values where 'alive' is true"):
        validate_replay(bad)
    bad = {k: v.copy() for k, v in replay.items()}
    bad["team_base"][0, 0] = np.nan
    with pytest.raises(ReplayError, match="'team_base' holds NaN"):
        validate_replay(bad)


def test_altitude_colours_run_along_the_colormap():
    colours = altitude_colours(np.array([-5.0, 0.0, 50.0, 100.0, 500.0]), (0.0, 100.0))
    assert colours.dtype == np.uint8
    assert colours[0].tolist() == colours[1].tolist() == [68, 1, 84]  # clipped below the range
    assert colours[3].tolist() == colours[4].tolist() == [253, 231, 37]
    assert colours[2].tolist() == [33, 144, 141]


def test_nice_ticks_are_round_and_inside():
    assert nice_ticks(-530.0, 530.0).tolist() == [-500.0, 0.0, 500.0]
    assert nice_ticks(-430.0, 430.0).tolist() == [-400.0, -200.0, 0.0, 200.0, 400.0]
    assert nice_ticks(3.0, 7.0, target=4).tolist() == [3.0, 4.0, 5.0, 6.0, 7.0]


def test_the_running_score_counts_kills_and_base_hits_per_team(replay):
    from swarm_evolve.viz.scene import build_scene

    replay = dict(replay)
    replay["base_hit_t"] = np.array([replay["t"][10]])
    replay["base_hit_agent"] = np.array([4], dtype=np.int32)  # a red agent hits the blue base
    replay["base_hit_team"] = np.array([0], dtype=np.int32)
    scene = build_scene(replay, 1)
    assert scene.tally[0].tolist() == [[0, 0], [0, 0]]
    assert scene.tally[10].tolist() == [[0, 0], [0, 1]]
    assert scene.tally[-1].tolist() == [[len(replay["kill_t"]), 0], [0, 1]]  # blue made every kill


def test_kills_name_both_teams_and_their_line_follows_the_shooter_for_a_second(replay):
    data = validate_replay(replay)
    scene = build_scene(data)
    killer, victim = data["kill_killer"], data["kill_victim"]
    assert scene.kills.killer.tolist() == killer.tolist()
    assert scene.kills.killer_team.tolist() == [0, 0] and scene.kills.victim_team.tolist() == [1, 1]  # blue on red
    first = int(scene.kills.first[0])
    np.testing.assert_allclose(scene.kills.killer_pos[0], data["pos"][first, killer[0]])
    # 1 s at dt 0.1 is 10 frames; a stride of 4 keeps it to round(1 / 0.4) = 2 frames.
    assert scene.kills.last.tolist() == (scene.kills.first + 10).tolist()
    assert (build_scene(data, 4).kills.last - build_scene(data, 4).kills.first).tolist() == [2, 2]
    for f in range(scene.n_frames):
        kills, a, b = scene.kill_lines(f)
        expected = [k for k in range(2) if scene.kills.first[k] <= f < scene.kills.first[k] + 10]
        assert kills.tolist() == expected, f"frame {f}"
        for k, shooter_end, victim_end in zip(kills, a, b):
            np.testing.assert_allclose(shooter_end, data["pos"][f, killer[k]])  # the shooter, where it is now
            np.testing.assert_allclose(victim_end, scene.kills.pos[k])
    # A shooter that is gone leaves its end where it fired from.
    data["alive"][first + 3:, killer[0]] = False
    scene = build_scene(data)
    _, a, _ = scene.kill_lines(first + 5)
    np.testing.assert_allclose(a[0], scene.kills.killer_pos[0])
