"""The score on screen: the engine records each team's running score, and the GIF's and the HTML player's
header show it, with the final result at the last frame as swarm-run prints it; the player fills its window;
swarm-run --render takes swarm-replay's drawing options."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageSequence

from tests.viz.browser import Browser, player_state
from swarm_evolve.sim import Simulator
from swarm_evolve.viz import load_replay, render, validate_replay
from swarm_evolve.viz.scene import build_scene, make_layout
from tests.conftest import MISSIONS

SMALL = MISSIONS / "base_attack_small.xml"
SHORT = ["run.duration=8"]


@pytest.fixture(scope="module")
def episode():
    """A short recorded episode of the small mission, with the blue attackers' base hits and red's kills."""
    return Simulator(SMALL, SHORT).run(seed=4, record=True)


def test_the_replay_records_each_teams_running_score_ending_in_the_result(episode):
    replay = validate_replay(episode.replay)
    names = list(replay["team_names"])
    assert replay["score"].shape == (len(replay["t"]), len(names))
    final = {name: episode.teams[name].score for name in names}
    np.testing.assert_array_equal(replay["score"][-1], [final[name] for name in names])
    # At the start nobody has scored; the score moves over the episode (agents close in, kills, base hits).
    assert np.all(replay["score"][0] <= 0) and np.ptp(replay["score"], axis=0).max() > 0


def test_recording_the_score_leaves_the_episode_as_it_is(episode):
    plain = Simulator(SMALL, SHORT).run(seed=4)
    assert plain.teams == episode.teams and plain.groups == episode.groups


def test_the_header_shows_the_running_score_and_the_final_result(episode):
    scene = build_scene(validate_replay(episode.replay), every=7)
    k = list(scene.team_names).index("blue")
    assert f"score {scene.score[3, k]:.3f}" in scene.team_label(3, k)
    last = scene.team_label(scene.n_frames - 1, k)
    # The last output frame (row 7 * (F - 1), not always the replay's last) shows the episode's result.
    assert f"final score {episode.teams['blue'].score:.3f}" in last
    assert f"({episode.teams['blue'].kills} kills, {episode.teams['blue'].base_hits} base hits)" in last


def test_a_replay_without_the_score_still_draws_counts(replay):
    del replay["score"]
    scene = build_scene(validate_replay(replay))
    assert scene.score is None and scene.team_label(0, 0) == "blue 3/3  (0 kills, 0 base hits)"


def test_a_malformed_score_is_refused_naming_the_key(replay):
    replay["score"] = replay["score"][:, :1]
    with pytest.raises(Exception, match=r"key 'score' has shape \(50, 1\), expected \(T, M\) where"):
        validate_replay(replay)


@pytest.fixture(scope="module")
def episode_page(episode, tmp_path_factory):
    return render(episode.replay, tmp_path_factory.mktemp("page") / "episode.html")


def test_the_player_header_shows_the_score_per_frame(episode, episode_page):
    replay = validate_replay(episode.replay)
    names = list(replay["team_names"])
    state = player_state(episode_page.parent, episode_page, "?seek=20")
    header = state["header"]
    assert re.match(r"base_attack_small   t = 2\.0+ s   frame 21/81$", header[0])
    for k, name in enumerate(names):
        assert header[1 + k].startswith(f"{name} ") and f"score {replay['score'][20, k]:.3f}" in header[1 + k]
    end = player_state(episode_page.parent, episode_page, "?seek=end")["header"]
    assert end[0].endswith("final result")
    for k, name in enumerate(names):
        assert f"final score {episode.teams[name].score:.3f}" in end[1 + k]


@pytest.mark.parametrize("window", [(800, 600), (1600, 1000)])
def test_the_player_fills_the_window_it_is_opened_in(episode_page, tmp_path, window):
    with Browser(tmp_path / "profile", episode_page, size=window) as browser:
        state = browser.state()
        left, top, width, height = state["canvas"]
        inner_w, inner_h = state["window"]
        # 8 px of margin on every side, the controls above.
        assert (left, inner_w - (left + width)) == (8, 8)
        assert inner_h - (top + height) == 8 and top < 60
        # The drawing is laid out for the canvas by make_layout's rule, at any size.
        for size in [(int(width), int(height)), (550, 609), (240, 180), (1234, 777)]:
            js = browser.evaluate(f"swarmPlayer.makeLayout({size[0]}, {size[1]})")
            py = make_layout(*size, n_teams=2)
            assert js["fontPx"] == py.font_px
            for name in ("header", "top", "side", "legend"):
                r = getattr(py, name)
                assert js[name] == [r.x, r.y, r.w, r.h], (size, name)
        # Resizing the window lays the page out again.
        browser._send("Emulation.setDeviceMetricsOverride", {"width": 1000, "height": 700, "deviceScaleFactor": 1,
                                                             "mobile": False}, browser._session)
        browser.wait_for("JSON.parse(document.getElementById('state').textContent).window[0] === 1000")
        assert browser.state()["canvas"][2] == 1000 - 16


def test_a_page_written_with_a_size_keeps_it(replay_path, tmp_path):
    page = render(replay_path, tmp_path / "fixed.html", size=(640, 480))
    assert player_state(tmp_path, page)["canvas"][2:] == [640, 480]


def swarm_run(*args, cwd=None):
    exe = shutil.which("swarm-run") or str(Path(sys.executable).with_name("swarm-run"))
    return subprocess.run([exe, *map(str, args)], capture_output=True, text=True, timeout=120, cwd=cwd)


def test_swarm_run_render_takes_the_drawing_options(tmp_path):
    gif = tmp_path / "run.gif"
    out = swarm_run(SMALL, "-O", "run.duration=3", "--render", gif, "--every", "5", "--size", "320x240",
                    "--fps", "4")
    assert out.returncode == 0, out.stderr
    with Image.open(gif) as image:
        frames = list(ImageSequence.Iterator(image))
        assert image.size == (320, 240) and len(frames) == 7  # 31 steps, every 5th
        assert frames[0].info["duration"] == 250


@pytest.mark.parametrize("args, message", [
    (["--render", "x.gif", "--size", "12x7"], "--size: size 12x7 is out of range"),
    (["--every", "3"], "--fps, --every and --size draw the episode: give them with --render OUT"),
])
def test_swarm_run_refuses_bad_drawing_options_before_the_episode(tmp_path, args, message):
    out = swarm_run(SMALL, *args, cwd=tmp_path)
    assert out.returncode == 2 and message in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "x.gif").exists()


def test_swarm_replay_and_swarm_run_share_the_drawing_options():
    from swarm_evolve.cli import replay, run

    def options(parser):
        return {a.dest: (a.default, a.help, a.metavar) for a in parser._actions if a.dest in ("fps", "every", "size")}

    assert options(replay.build_parser()) == options(run.build_parser()) and len(options(run.build_parser())) == 3


def test_the_file_keeps_the_score(episode, tmp_path):
    episode.save_replay(tmp_path / "r.npz")
    np.testing.assert_array_equal(load_replay(tmp_path / "r.npz")["score"], episode.replay["score"])
