"""GIF output through swarm_evolve.viz.render: frame count, size, timing, and that frames show the replay."""

from __future__ import annotations

import math

import numpy as np
import pytest
from PIL import Image, ImageSequence

from swarm_evolve.viz import RenderError, ReplayError, render, validate_replay
from swarm_evolve.viz import scene as style
from swarm_evolve.viz.scene import make_layout

SIZE = (320, 240)


def frames_of(path) -> list[np.ndarray]:
    with Image.open(path) as gif:
        return [np.asarray(frame.convert("RGB")) for frame in ImageSequence.Iterator(gif)]


def top_panel(frame: np.ndarray) -> np.ndarray:
    """The top-view pixels only (no header clock, no legend), to see what the agents and events do."""
    top = make_layout(*SIZE).top
    return frame[int(top.y) + 1:int(top.y + top.h) - 1, int(top.x) + 1:int(top.x + top.w) - 1]


def pixels_of(region: np.ndarray, colour) -> int:
    return int(np.all(region == np.asarray(colour, dtype=np.uint8), axis=-1).sum())


@pytest.fixture
def gif(replay_path, tmp_path):
    return render(replay_path, tmp_path / "run.gif", size=SIZE)


@pytest.mark.parametrize("every", [1, 3, 7])
def test_frame_count_is_ceil_steps_over_stride_and_size_is_as_asked(replay_path, tmp_path, every):
    out = render(replay_path, tmp_path / "run.gif", every=every, size=f"{SIZE[0]}x{SIZE[1]}")
    with Image.open(out) as image:
        assert image.format == "GIF"
        assert image.n_frames == math.ceil(50 / every)
        assert image.size == SIZE


def test_frame_duration_follows_fps_and_defaults_to_real_time_but_smooth(replay, replay_path, tmp_path):
    with Image.open(render(replay_path, tmp_path / "a.gif", fps=5, size=SIZE)) as image:
        assert image.info["duration"] == 200
    # dt 0.1 s drawn every 5 steps is 0.5 s of replay per frame: real time (2 frames/s) would stutter, so the
    # default is the 15 frames/s floor, 67 ms a frame (GIF stores hundredths: 60 or 70).
    with Image.open(render(replay_path, tmp_path / "b.gif", every=5, size=SIZE)) as image:
        assert image.info["duration"] in (60, 70)
    # dt 0.04 s is 25 frames/s: real time, 40 ms a frame.
    replay["t"] = replay["t"] * 0.4
    replay["dt"] = np.array(0.04)
    with Image.open(render(replay, tmp_path / "c.gif", size=SIZE)) as image:
        assert image.info["duration"] == 40


def test_frames_are_not_blank_and_show_both_teams(gif, replay):
    blue, red = (tuple(c) for c in replay["team_colour"])
    for frame in frames_of(gif):
        assert frame.std() > 20
        panel = top_panel(frame)
        assert pixels_of(panel, blue) > 10 and pixels_of(panel, red) > 5


def test_frames_change_as_agents_move(gif):
    panels = [top_panel(frame).astype(int) for frame in frames_of(gif)]
    for a, b in zip(panels, panels[5:]):
        assert np.any(a != b, axis=-1).sum() > 20


def test_shots_show_at_their_time_and_kills_stay_marked(gif, replay):
    frames = [top_panel(frame) for frame in frames_of(gif)]
    hit_frames = {int(round(t / 0.1)) for t, hit in zip(replay["shot_t"], replay["shot_hit"]) if hit}
    for f, panel in enumerate(frames):
        hit_drawn = pixels_of(panel, style.SHOT_HIT) > 0
        # A hit line lasts 0.3 s (3 frames here) from its step on.
        assert hit_drawn == any(h <= f < h + 3 for h in hit_frames), f"frame {f}"
    kill_rows = sorted(int(round(t / 0.1)) for t in replay["kill_t"])
    marks = [pixels_of(panel, style.KILL) for panel in frames]
    # Lines and agents passing over a marker hide a few of its pixels, so compare the kill counts coarsely:
    # none before the first kill, one marker until the second, two after.
    first, second = kill_rows
    assert max(marks[:first]) == 0
    assert 0 < min(marks[first:second]) and max(marks[first:second]) < min(marks[second:])


def test_collisions_and_base_hits_are_drawn(replay, tmp_path):
    replay.update(
        collision_t=np.array([1.0]), collision_a=np.array([1], np.int32), collision_b=np.array([-1], np.int32),
        collision_kind=np.array(["ground"]),
        base_hit_t=np.array([2.0]), base_hit_agent=np.array([2], np.int32), base_hit_team=np.array([1], np.int32),
    )
    replay["alive"][10:, 1] = False
    replay["alive"][20:, 2] = False
    frames = [top_panel(frame) for frame in frames_of(render(replay, tmp_path / "events.gif", size=SIZE))]
    collisions = [pixels_of(panel, style.COLLISION) for panel in frames]
    flashes = [pixels_of(panel, style.BASE_FLASH) for panel in frames]
    assert collisions[9] == 0 and all(c > 0 for c in collisions[10:])
    assert flashes[19] == 0 and all(f > 0 for f in flashes[20:30]) and flashes[30] == 0


def test_render_takes_a_dict_and_creates_the_output_folder(replay, tmp_path):
    out = render(replay, tmp_path / "new" / "folder" / "run.gif", size=SIZE, every=10)
    assert out.is_file() and Image.open(out).n_frames == 5


def test_failed_render_leaves_an_earlier_output_untouched(replay, replay_path, tmp_path):
    out = render(replay_path, tmp_path / "run.gif", size=SIZE, every=10)
    before = out.read_bytes()
    del replay["pos"]
    with pytest.raises(ReplayError):
        render(replay, out, size=SIZE)
    assert out.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["replay.npz", "run.gif"]


@pytest.mark.parametrize("kwargs, match", [
    ({"out_path": "run.avi"}, "unsupported extension '.avi'.*.gif, .mp4, .html"),
    ({"size": "320by240"}, "WIDTHxHEIGHT"),
    ({"size": (100, 100)}, "out of range"),
    ({"every": 0}, "every"),
    ({"fps": -1.0}, "fps"),
])
def test_bad_requests_are_render_errors(replay, tmp_path, kwargs, match):
    kwargs = {"out_path": tmp_path / "run.gif", **kwargs}
    with pytest.raises(RenderError, match=match):
        render(replay, **kwargs)


def test_real_time_fps_is_capped(replay, tmp_path):
    replay["t"] = replay["t"] / 10  # dt 0.01 s would be 100 frames per second
    replay["dt"] = np.array(0.01)
    validate_replay(replay)
    with Image.open(render(replay, tmp_path / "fast.gif", size=SIZE)) as image:
        assert image.info["duration"] == 20


def _segment_pixels(frame: np.ndarray, a, b, colour, lo=0.25, hi=0.75) -> float:
    """The share of points along the middle of the pixel segment a-b within 1 px of `colour`."""
    hits = []
    for u in np.linspace(lo, hi, 25):
        x, y = (round(a[k] + u * (b[k] - a[k])) for k in range(2))
        patch = frame[y - 1:y + 2, x - 1:x + 2].astype(int)
        hits.append(bool((np.abs(patch - np.asarray(colour, int)).max(axis=-1) == 0).any()))
    return float(np.mean(hits))


def test_a_kill_line_joins_the_shooter_to_the_victim_in_the_shooters_colour_for_a_second(gif, replay):
    from swarm_evolve.viz.raster import FrameRenderer
    from swarm_evolve.viz.scene import build_scene

    scene = build_scene(validate_replay(replay))
    renderer = FrameRenderer(scene, *SIZE)
    frames = frames_of(gif)
    blue = replay["team_colour"][0]
    for k in range(2):
        first, killer = int(scene.kills.first[k]), int(replay["kill_killer"][k])
        victim_px = renderer.view.top(renderer.layout, *scene.kills.pos[k, :2])
        for f in range(first - 2, first + 12):
            shooter_px = renderer.view.top(renderer.layout, *replay["pos"][f, killer, :2])
            share = _segment_pixels(frames[f], shooter_px, victim_px, blue)
            if first <= f < first + 10:
                assert share > 0.9, f"kill {k} frame {f}: line missing"
            else:
                assert share < 0.2, f"kill {k} frame {f}: line drawn outside its second"


def test_a_kill_cross_is_in_the_victims_team_colour(gif, replay):
    from swarm_evolve.viz.raster import FrameRenderer
    from swarm_evolve.viz.scene import build_scene

    scene = build_scene(validate_replay(replay))
    renderer = FrameRenderer(scene, *SIZE)
    last = frames_of(gif)[-1].astype(int)
    red = replay["team_colour"][1].astype(int)
    for x, y, _ in scene.kills.pos:
        cx, cy = (round(v) for v in renderer.view.top(renderer.layout, x, y))
        patch = last[cy - 2:cy + 3, cx - 2:cx + 3]
        assert (np.abs(patch - red).max(axis=-1) == 0).sum() >= 3  # the victim's colour at the centre
        assert (patch.max(axis=-1) == 0).sum() >= 3  # on a black cross
