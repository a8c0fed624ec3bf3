"""Writing a Scene as one self-contained HTML player: swarm_evolve.viz.player_page with the replay inlined.

The per-frame tracks (positions, headings, alive flags, clock, score) are most of a replay, so they travel
as base64 of zlib-deflated little-endian binary arrays that the page inflates (the browser's own
DecompressionStream) into TypedArrays; everything else is JSON.
"""

from __future__ import annotations

import base64
import html
import json
import zlib
from pathlib import Path

import numpy as np

from swarm_evolve.viz import scene as style
from swarm_evolve.viz.player_page import page_template
from swarm_evolve.viz.render import DEFAULT_SIZE, MIN_SIZE
from swarm_evolve.viz.scene import COLORMAP, TEAMS_PER_HEADER_LINE, Scene

# Positions are uint16 steps across the replay's extents on each axis: 3 cm on a 2 km field, 1.5 m on a
# 100 km one, finer than a pixel of the whole-field view. Headings are int16 ten-thousandths of a radian.
POSITION_LEVELS = 65535
YAW_UNITS_PER_RAD = 10000


def html_page(scene: Scene, fps: float, size: tuple[int, int] | None) -> str:
    """The page; `size` (width, height) fixes the canvas, None lets it fill the browser window."""
    data = json.dumps(player_data(scene, fps, size), separators=(",", ":"))
    # Inside <script> only "</script" (and "<!--") could end the data early; "<" occurs in JSON only within
    # strings (mission or team names), where \u003c is the same character. Base64 has no "<".
    data = data.replace("<", "\\u003c")
    width, height = size or DEFAULT_SIZE  # a window-filling page starts at the default size until it runs
    return (page_template().replace("__TITLE__", html.escape(f"swarm replay: {scene.mission}"))
            .replace("__WIDTH__", str(width))
            .replace("__HEIGHT__", str(height))
            .replace("__DATA__", data))


def write_html(scene: Scene, path: Path, fps: float, size: tuple[int, int] | None) -> None:
    path.write_text(html_page(scene, fps, size), encoding="utf-8")


def player_data(scene: Scene, fps: float, size: tuple[int, int] | None) -> dict:
    """The JSON the player reads; `tracks` holds the binary arrays (layout in docs/replay.md). The page
    lays itself out (scene.make_layout's rule) at `size`, or at the window's size when it is None."""

    def dm(points: np.ndarray) -> np.ndarray:  # event positions: integer decimetres, few enough for JSON
        return np.round(np.asarray(points, dtype=float).reshape(-1, 3) * 10).astype(np.int64)

    shots = np.column_stack([scene.shots.first, scene.shots.last, scene.shots.hit.astype(np.int64),
                             dm(scene.shots.a), dm(scene.shots.b)])
    kills = scene.kills
    groups = scene.team_groups or tuple(() for _ in scene.team_names)
    return {
        "mission": scene.mission,
        "fps": fps,
        "frameDt": scene.frame_dt,
        "size": list(size) if size else None,
        "minSize": list(MIN_SIZE),
        "teamsPerHeaderLine": TEAMS_PER_HEADER_LINE,
        "extents": {"x": scene.x_range, "y": scene.y_range, "z": scene.z_range},
        "colormap": COLORMAP,
        "colours": {
            "background": style.BACKGROUND, "panel": style.PANEL, "border": style.BORDER, "grid": style.GRID,
            "muted": style.MUTED, "text": style.TEXT, "ground": style.GROUND, "shotHit": style.SHOT_HIT,
            "shotMiss": style.SHOT_MISS, "kill": style.KILL, "collision": style.COLLISION,
            "baseFlash": style.BASE_FLASH,
        },
        "teams": [
            {"name": name, "colour": [int(c) for c in colour], "base": [float(v) for v in base],
             "radius": float(radius), "groups": list(team_groups) if len(team_groups) > 1 else []}
            for name, colour, base, radius, team_groups in zip(scene.team_names, scene.team_colour,
                                                                scene.team_base, scene.team_base_radius, groups)
        ],
        "team": scene.team_index.tolist(),
        "kind": scene.kind,
        "tracks": tracks(scene),
        "tally": _tracks_entry(scene.tally.astype("<i4")),  # (F,M,2): each team's kills and base hits so far
        # (F,M) each team's running score and (M,) the final one, for replays that record the score
        "score": None if scene.score is None else _tracks_entry(scene.score.astype("<f8")),
        "finalScore": None if scene.final_score is None else scene.final_score.tolist(),
        "shots": shots.tolist(),
        # first, last (line), killer, killer's team, victim's team, victim position, killer position (dm)
        "kills": np.column_stack([kills.first, kills.last, kills.killer, kills.killer_team, kills.victim_team,
                                  dm(kills.pos), dm(kills.killer_pos)]).astype(np.int64).tolist(),
        "collisions": np.column_stack([scene.collisions.first, dm(scene.collisions.pos)]).tolist(),
        "baseHits": np.column_stack([scene.base_hits.first, scene.base_hits.last, scene.base_hits.team]).tolist(),
    }


def tracks(scene: Scene) -> dict:
    """Positions (F,N,3) as uint16 steps from `origin` by `step` metres per axis, yaw (F,N) int16, alive
    (F,N) one bit each (little-endian bit order, frame-major), and the clock (F,) float64."""
    low = np.array([scene.x_range[0], scene.y_range[0], scene.z_range[0]])
    high = np.array([scene.x_range[1], scene.y_range[1], scene.z_range[1]])
    step = (high - low) / POSITION_LEVELS
    # Positions of gone agents are not drawn; clipping keeps them (and rounding at the edges) in range.
    levels = np.clip(np.round((scene.pos - low) / step), 0, POSITION_LEVELS).astype("<u2")
    yaw = np.round(np.angle(np.exp(1j * scene.yaw)) * YAW_UNITS_PER_RAD).astype("<i2")
    return {
        "pos": _tracks_entry(levels, by_frame=True) | {"origin": low.tolist(), "step": step.tolist()},
        "yaw": _tracks_entry(yaw, by_frame=True) | {"scale": 1 / YAW_UNITS_PER_RAD},
        "alive": _tracks_entry(np.packbits(scene.alive.ravel(), bitorder="little")),
        "t": _tracks_entry(scene.t.astype("<f8")),
    }


_TYPED_ARRAYS = {"u1": "Uint8Array", "u2": "Uint16Array", "i2": "Int16Array", "i4": "Int32Array",
                 "f8": "Float64Array"}


def _tracks_entry(array: np.ndarray, by_frame: bool = False) -> dict:
    """{"type": the JS TypedArray, "data": base64 of the deflated little-endian bytes}. by_frame: each frame
    is stored as its difference from the one before (wrapping around like the integer type), and "row" says
    how many values a frame has: agents move little between frames, so the differences deflate about three
    times smaller than the values."""
    entry = {"type": _TYPED_ARRAYS[array.dtype.str[1:]]}
    if by_frame:
        entry["row"] = int(np.prod(array.shape[1:]))
        array = np.diff(array, axis=0, prepend=np.zeros_like(array[:1]))  # integer arithmetic wraps, as in JS
    entry["data"] = base64.b64encode(zlib.compress(np.ascontiguousarray(array).tobytes(), 6)).decode("ascii")
    return entry

