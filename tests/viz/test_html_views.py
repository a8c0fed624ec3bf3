"""The HTML player's views in headless Chromium: kill lines, zoom-to-fit, wheel zoom and drag for large
swarms, the 3-D and chase views, the legend's groups, and the page size of the binary tracks."""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest

from tests.viz.browser import Browser, player_state, screenshot
from swarm_evolve.viz import make_synthetic_replay, render, validate_replay
from swarm_evolve.viz.scene import build_scene, fit_view, make_layout

SIZE = (640, 480)
FULL_RADIUS = max(2, round(make_layout(*SIZE).font_px * 0.35))


@pytest.fixture
def page(replay_path, tmp_path):
    return render(replay_path, tmp_path / "run.html", size=SIZE)


def swarm_replay(n: int = 300) -> dict:
    """n agents on a 10 m grid, flying +x together far from both bases: a dense swarm in a wide field."""
    replay = make_synthetic_replay(T=20, N=n, seed=1)
    side = math.ceil(math.sqrt(n))
    grid = np.array([(1500.0 + 10 * (i % side), 10.0 * (i // side), 100.0) for i in range(n)])
    replay["pos"] = grid[None] + np.outer(replay["t"] * 5.0, [1.0, 0.0, 0.0])[:, None, :]
    return replay


@pytest.fixture
def swarm_page(tmp_path):
    return render(swarm_replay(), tmp_path / "swarm_evolve.html", size=SIZE)


def test_a_kill_line_shows_from_the_kills_frame_for_a_second(page, replay, tmp_path):
    first = int(round(replay["kill_t"][0] / 0.1))
    for seek, lines in ((first - 1, 0), (first, 1), (first + 9, 1), (first + 10, 0)):
        assert player_state(tmp_path, page, f"?seek={seek}")["killLines"] == lines, f"frame {seek}"
    # On screen: the shooter team's colour along the line from the shooter (where it is now) to the victim.
    state = player_state(tmp_path, page, f"?seek={first + 5}")
    left, top = (round(v) for v in state["canvas"][:2])
    image = screenshot(tmp_path, page, f"?seek={first + 5}").astype(int)
    scene = build_scene(validate_replay(replay))
    layout = make_layout(*SIZE)
    view = fit_view(scene, layout)
    killer = int(replay["kill_killer"][0])
    a = view.top(layout, *replay["pos"][first + 5, killer, :2])
    b = view.top(layout, *scene.kills.pos[0, :2])
    blue = replay["team_colour"][0].astype(int)
    near = []
    for u in np.linspace(0.25, 0.75, 25):
        x, y = (round(a[k] + u * (b[k] - a[k])) for k in range(2))
        patch = image[top + y - 1:top + y + 2, left + x - 1:left + x + 2]
        near.append((np.abs(patch - blue).max(axis=-1) < 12).any())
    assert np.mean(near) > 0.9


def test_a_large_swarm_opens_fitted_to_its_agents_with_glyphs_it_can_tell_apart(swarm_page, tmp_path):
    replay = swarm_replay()
    fitted = player_state(tmp_path, swarm_page)
    assert fitted["fit"] and fitted["zoom"] > 5
    live = replay["pos"][0]
    np.testing.assert_allclose(fitted["centre"], (live[:, :2].min(axis=0) + live[:, :2].max(axis=0)) / 2, atol=0.5)
    assert fitted["visibleAgents"] == fitted["drawnAgents"] == 300
    assert fitted["glyphRadius"] == FULL_RADIUS
    whole = player_state(tmp_path, swarm_page, "?fit=0")
    assert not whole["fit"] and whole["zoom"] == 1
    # The whole field crowds the 10 m grid into a few pixels: glyphs shrink to the smallest size.
    assert whole["glyphRadius"] == 1.5 < fitted["glyphRadius"]
    # A small replay opens on the whole field.
    assert not player_state(tmp_path, render(make_synthetic_replay(T=5, N=200), tmp_path / "small.html",
                                             size=SIZE))["fit"]


def test_the_wheel_zooms_about_the_cursor_and_a_drag_pans(swarm_page, tmp_path):
    layout = make_layout(*SIZE)
    top = layout.top
    with Browser(tmp_path / "profile", swarm_page, "?fit=0") as browser:
        before = browser.state()
        left, page_top = before["canvas"][:2]
        scale = fit_view(build_scene(validate_replay(swarm_replay())), layout).scale
        cursor = (round(top.x + 0.7 * top.w), round(top.y + 0.3 * top.h))  # whole pixels, as events carry

        def world(state, px, py):  # the world point at a canvas pixel of the top view
            s = scale * state["zoom"]
            return (state["centre"][0] + (px - top.x - top.w / 2) / s,
                    state["centre"][1] - (py - top.y - top.h / 2) / s)

        browser.mouse("mouseWheel", left + cursor[0], page_top + cursor[1], deltaX=0, deltaY=-250)
        zoomed = browser.state()
        assert zoomed["zoom"] == pytest.approx(math.exp(0.5), rel=1e-6) and not zoomed["fit"]
        np.testing.assert_allclose(world(zoomed, *cursor), world(before, *cursor), atol=1e-6)
        # Dragging 100 px right and 40 px down moves the view's centre the other way, in metres.
        start = (left + top.x + top.w / 2, page_top + top.y + top.h / 2)
        browser.mouse("mousePressed", *start, button="left", buttons=1, clickCount=1)
        browser.mouse("mouseMoved", start[0] + 100, start[1] + 40, button="left", buttons=1)
        browser.mouse("mouseReleased", start[0] + 100, start[1] + 40, button="left", buttons=0, clickCount=1)
        panned = browser.state()
        s = scale * panned["zoom"]
        np.testing.assert_allclose(panned["centre"], [zoomed["centre"][0] - 100 / s, zoomed["centre"][1] + 40 / s],
                                   atol=1e-6)


def panel_pixels(tmp_path, page, query, name):
    state = player_state(tmp_path, page, query)
    left, top = (round(v) for v in state["canvas"][:2])
    layout = make_layout(*SIZE)
    image = screenshot(tmp_path, page, query, name)
    rows = slice(top + round(layout.top.y) + 2, top + round(layout.side.y + layout.side.h) - 2)
    return state, image[rows, left + round(layout.top.x) + 2:left + round(layout.top.x + layout.top.w) - 2].astype(int)


def test_the_3d_view_draws_every_agent_and_turns(page, replay, tmp_path):
    state, a = panel_pixels(tmp_path, page, "?view=3d&seek=10", "a.png")
    assert state["view"] == "3d" and state["drawnAgents"] == state["visibleAgents"] == 6
    camera = state["camera"]
    assert camera["azimuth"] == 300 and camera["elevation"] == 35
    for colour in replay["team_colour"]:
        assert (np.abs(a - colour.astype(int)).max(axis=-1) < 8).sum() > 20
    turned, b = panel_pixels(tmp_path, page, "?view=3d&seek=10&azimuth=30&elevation=60", "b.png")
    assert turned["camera"]["azimuth"] == 30 and turned["camera"]["elevation"] == 60
    assert np.any(a != b, axis=-1).sum() > 1000
    # The camera is where the angles put it: azimuth from +x counter-clockwise, elevation above the target.
    eye, target = np.array(turned["camera"]["eye"]), np.array(turned["camera"]["target"])
    d = eye - target
    assert math.degrees(math.atan2(d[1], d[0])) == pytest.approx(30)
    assert math.degrees(math.atan2(d[2], math.hypot(d[0], d[1]))) == pytest.approx(60)
    with Browser(tmp_path / "profile", page, "?view=3d&seek=10") as browser:  # dragging turns the camera
        left, top = browser.state()["canvas"][:2]
        browser.mouse("mousePressed", left + 300, top + 200, button="left", buttons=1, clickCount=1)
        browser.mouse("mouseMoved", left + 350, top + 210, button="left", buttons=1)
        browser.mouse("mouseReleased", left + 350, top + 210, button="left", buttons=0, clickCount=1)
        dragged = browser.state()["camera"]
    assert dragged["azimuth"] == pytest.approx(280) and dragged["elevation"] == pytest.approx(39)


def test_the_chase_view_looks_from_behind_the_followed_agent(page, replay, tmp_path):
    state = player_state(tmp_path, page, "?view=chase&follow=1&seek=20")
    assert state["view"] == "chase" and state["follow"] == 1 and state["drawnAgents"] >= 1
    target, eye = np.array(state["camera"]["target"]), np.array(state["camera"]["eye"])
    np.testing.assert_allclose(target, replay["pos"][20, 1], atol=0.05)
    np.testing.assert_allclose(state["followPos"], target)
    behind = math.atan2(eye[1] - target[1], eye[0] - target[0])
    heading = replay["att"][20, 1, 2]
    assert math.cos(behind - heading) == pytest.approx(-1, abs=1e-6)
    # Without an agent to follow, the chase view takes the first live one.
    assert player_state(tmp_path, page, "?view=chase")["follow"] == 0


def test_the_legend_lists_a_teams_groups(replay, tmp_path):
    plain = render(replay, tmp_path / "plain.html", size=SIZE)
    replay["group"] = np.array(["blue.escort", "blue.strike", "blue.strike", "red.0", "red.0", "red.0"])
    replay["group_names"] = np.array(["blue.escort", "blue.strike", "red.0"])
    grouped = render(replay, tmp_path / "grouped.html", size=SIZE)
    data = json.loads(re.search(r'id="replay-data">(.*?)</script>', grouped.read_text(), re.S).group(1))
    assert [team["groups"] for team in data["teams"]] == [["blue.escort", "blue.strike"], []]

    def legend_ink(page, name):
        state = player_state(tmp_path, page)
        left, top = (round(v) for v in state["canvas"][:2])
        box = make_layout(*SIZE).legend
        image = screenshot(tmp_path, page, "", name)[top + round(box.y):top + round(box.y + box.h),
                                                     left + round(box.x):left + round(box.x + box.w)]
        return int((image.astype(int).sum(axis=-1) < 500).sum())

    assert legend_ink(grouped, "grouped.png") > legend_ink(plain, "plain.png") + 50


def test_the_page_is_much_smaller_than_its_positions_as_json(tmp_path):
    # The page used to hold positions as JSON integer decimetres; the whole page is now under half of that.
    replay = make_synthetic_replay(T=400, N=300, seed=2)
    page = render(replay, tmp_path / "big.html", size=SIZE)
    as_json = json.dumps(np.round(replay["pos"] * 10).astype(int).reshape(400, -1).tolist(), separators=(",", ":"))
    assert page.stat().st_size < 0.5 * len(as_json)
