"""The HTML player, checked as a file and in real headless Chromium (Debian's `chromium` package).

The page keeps its state (frame, nFrames, drawnAgents, centre, ...) as JSON in the hidden #state element, and
reads ?seek=, ?follow=, ?zoom= and ?play=1 from its URL, so `chromium --dump-dom` shows what it drew.
"""

from __future__ import annotations

import html
import json
import re
import shutil
import subprocess

import numpy as np
import pytest
from PIL import Image

from swarm.viz import render
from swarm.viz.scene import make_layout

SIZE = (640, 480)


def chromium() -> str:
    path = shutil.which("chromium")
    if path is None:
        pytest.fail("the HTML player tests need Debian's chromium browser: apt-get install -y chromium")
    return path


def run_chromium(tmp_path, page, query: str, *mode: str) -> str:
    # A profile folder per run: parallel or repeated runs never share (or lock) one.
    command = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
               f"--user-data-dir={tmp_path / 'profile'}", "--virtual-time-budget=3000", *mode,
               f"{page.resolve().as_uri()}{query}"]
    result = subprocess.run(command, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def player_state(tmp_path, page, query: str = "") -> dict:
    dom = run_chromium(tmp_path, page, query, "--dump-dom")
    match = re.search(r'<output id="state"[^>]*>(.*?)</output>', dom, re.S)
    assert match and match.group(1), "the player did not write its state; did its script fail?"
    return json.loads(html.unescape(match.group(1)))


def screenshot(tmp_path, page, query: str = "", name: str = "shot.png") -> np.ndarray:
    out = tmp_path / name
    run_chromium(tmp_path, page, query, f"--screenshot={out}", "--window-size=1000,800", "--hide-scrollbars")
    with Image.open(out) as image:
        return np.asarray(image.convert("RGB"))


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


def test_positions_are_embedded_in_decimetres(page, replay):
    data = embedded_data(page.read_text())
    assert len(data["pos"]) == 50 and all(isinstance(v, int) for v in data["pos"][0])
    np.testing.assert_allclose(np.array(data["pos"][7]).reshape(6, 3) / 10, replay["pos"][7], atol=0.051)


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
