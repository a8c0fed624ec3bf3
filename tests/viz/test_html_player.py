"""The HTML player, checked as a file and in real headless Chromium (Debian's `chromium` package).

The page keeps its state (frame, nFrames, drawnAgents, centre, ...) as JSON in the hidden #state element, and
reads ?seek=, ?follow=, ?zoom= and ?play=1 from its URL, so `chromium --dump-dom` shows what it drew.
"""

from __future__ import annotations

import base64
import json
import re
import zlib

import numpy as np
import pytest

from tests.viz.browser import Browser, player_state, screenshot
from swarm_evolve.viz import render
from swarm_evolve.viz.scene import make_layout

SIZE = (640, 480)


@pytest.fixture
def page(replay_path, tmp_path):
    return render(replay_path, tmp_path / "run.html", size=SIZE)


def embedded_data(text: str) -> dict:
    match = re.search(r'<script type="application/json" id="replay-data">(.*?)</script>', text, re.S)
    return json.loads(match.group(1))


def test_page_is_self_contained(page):
    text = page.read_text()
    assert not re.search(r"https?://|//cdn|\bsrc\s*=|<link\b|@import", text)
    for element in ('id="play"', 'id="scrub"', 'id="speed"', 'id="follow"', 'id="canvas"', 'type="range"'):
        assert element in text


def decoded(track: dict) -> np.ndarray:
    """A track as docs/replay.md describes it: base64, zlib, little-endian; with "row", frame differences."""
    dtype = {"Uint8Array": "<u1", "Uint16Array": "<u2", "Int16Array": "<i2", "Float64Array": "<f8"}[track["type"]]
    values = np.frombuffer(zlib.decompress(base64.b64decode(track["data"])), dtype=dtype)
    if "row" in track:
        values = np.cumsum(values.reshape(-1, track["row"]), axis=0, dtype=dtype).ravel()  # wraps as encoded
    return values


def test_tracks_are_embedded_as_binary_arrays(page, replay):
    tracks = embedded_data(page.read_text())["tracks"]
    pos = tracks["pos"]
    assert pos["type"] == "Uint16Array" and len(decoded(pos)) == 50 * 6 * 3
    metres = np.asarray(pos["origin"]) + decoded(pos).reshape(50, 6, 3) * np.asarray(pos["step"])
    live = replay["alive"]
    np.testing.assert_allclose(metres[live], replay["pos"][live], atol=max(pos["step"]) / 2 + 1e-9)
    alive = np.unpackbits(decoded(tracks["alive"]), bitorder="little")[:50 * 6].reshape(50, 6)
    np.testing.assert_array_equal(alive.astype(bool), live)
    np.testing.assert_allclose(decoded(tracks["yaw"]) * tracks["yaw"]["scale"], replay["att"][:, :, 2].ravel(),
                               atol=0.5e-4 + 1e-9)
    np.testing.assert_array_equal(decoded(tracks["t"]), replay["t"])


def test_the_browser_decodes_the_replays_tracks(page, replay, tmp_path):
    with Browser(tmp_path / "profile", page) as browser:
        pos = np.array(browser.evaluate(
            "Array.from({length: 50}, (_, f) => Array.from({length: 6}, (_, i) => swarmPlayer.positionOf(f, i)))"))
        alive = np.array(browser.evaluate(
            "Array.from({length: 50}, (_, f) => Array.from({length: 6}, (_, i) => swarmPlayer.aliveAt(f, i)))"))
        yaw = np.array(browser.evaluate(
            "Array.from({length: 50}, (_, f) => Array.from({length: 6}, (_, i) => swarmPlayer.yawOf(f, i)))"))
    step = max(embedded_data(page.read_text())["tracks"]["pos"]["step"])
    live = replay["alive"]
    np.testing.assert_array_equal(alive, live)
    np.testing.assert_allclose(pos[live], replay["pos"][live], atol=step / 2 + 1e-9)
    np.testing.assert_allclose(yaw, replay["att"][:, :, 2], atol=0.5e-4 + 1e-9)


def test_names_cannot_break_out_of_the_page(replay, tmp_path):
    replay["mission"] = np.array("</script><script>alert(1)</script>")
    text = render(replay, tmp_path / "evil.html", size=SIZE).read_text()
    assert text.count("</script>") == 2  # the data block and the player script, nothing injected
    assert embedded_data(text)["mission"] == str(replay["mission"])
    assert "<title>swarm replay: &lt;/script&gt;" in text


def test_first_frame_draws_every_agent(page):
    state = player_state(page.parent, page)
    assert state["frame"] == 0 and state["nFrames"] == 50
    assert state["drawnAgents"] == 6


def test_seek_to_the_end_shows_the_last_frame(page, replay):
    state = player_state(page.parent, page, "?seek=end")
    assert state["frame"] == state["nFrames"] - 1 == 49
    assert state["drawnAgents"] == int(replay["alive"][-1].sum()) == 4


def test_stride_sets_the_frame_count(replay_path, tmp_path):
    page = render(replay_path, tmp_path / "strided.html", every=4, size=SIZE)
    state = player_state(tmp_path, page, "?seek=end")
    assert state["nFrames"] == 13 and state["frame"] == 12


def test_follow_centres_the_view_on_the_agent(page, replay):
    state = player_state(page.parent, page, "?seek=30&follow=2&zoom=4")
    assert state["follow"] == 2 and state["zoom"] == 4
    np.testing.assert_allclose(state["centre"], replay["pos"][30, 2, :2], atol=0.06)
    # A dead agent is followed to where it was last alive.
    victim = int(replay["kill_victim"][0])
    died = int(np.argmin(replay["alive"][:, victim]))
    state = player_state(page.parent, page, f"?seek=end&follow={victim}")
    np.testing.assert_allclose(state["centre"], replay["pos"][died - 1, victim, :2], atol=0.06)


def test_play_advances_in_replay_time(page):
    # 3 s of virtual time at real-time speed (10 frames a second) plays about 30 frames.
    state = player_state(page.parent, page, "?play=1")
    assert 20 <= state["frame"] <= 40


def test_screenshot_shows_a_drawn_canvas_that_changes_with_the_frame(page, replay):
    left, top, width, height = (round(v) for v in player_state(page.parent, page)["canvas"])
    assert (width, height) == SIZE

    def canvas_of(query, name):
        return screenshot(page.parent, page, query, name)[top:top + height, left:left + width].astype(int)

    first, last = canvas_of("", "first.png"), canvas_of("?seek=end", "last.png")
    # An undrawn canvas is transparent: one flat page colour (std 0), and no team colours anywhere.
    for image in (first, last):
        assert image.std() > 10
        for colour in replay["team_colour"]:
            assert (np.abs(image - colour.astype(int)).max(axis=-1) < 8).sum() > 20
    # Outside the header line (the clock), the top view changes because agents moved and died.
    panel = make_layout(*SIZE).top
    rows = slice(round(panel.y) + 2, round(panel.y + panel.h) - 2)
    cols = slice(round(panel.x) + 2, round(panel.x + panel.w) - 2)
    changed = np.any(first[rows, cols] != last[rows, cols], axis=-1)
    assert changed.sum() > 100
