"""Writing a Scene as one self-contained HTML player (swarm.viz.player_page with the data inlined as JSON)."""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np

from swarm.viz import scene as style
from swarm.viz.player_page import PAGE
from swarm.viz.scene import COLORMAP, Rect, Scene, make_layout


def html_page(scene: Scene, fps: float, width: int, height: int) -> str:
    data = json.dumps(player_data(scene, fps, width, height), separators=(",", ":"))
    # Inside <script> only "</script" (and "<!--") could end the data early; "<" occurs in JSON only within
    # strings (mission or team names), where \u003c is the same character.
    data = data.replace("<", "\\u003c")
    return (PAGE.replace("__TITLE__", html.escape(f"swarm replay: {scene.mission}"))
            .replace("__WIDTH__", str(width))
            .replace("__HEIGHT__", str(height))
            .replace("__DATA__", data))


def write_html(scene: Scene, path: Path, fps: float, width: int, height: int) -> None:
    path.write_text(html_page(scene, fps, width, height), encoding="utf-8")


def player_data(scene: Scene, fps: float, width: int, height: int) -> dict:
    """The JSON the player reads. Positions are integer decimetres (0.1 m) and yaw integer centiradians,
    which keeps a 2,000-step, 70-agent replay to a few megabytes."""
    layout = make_layout(width, height)
    decimetres = np.round(scene.pos * 10).astype(np.int64)
    alive = np.where(scene.alive, "1", "0")

    def dm(points: np.ndarray) -> np.ndarray:
        return np.round(np.asarray(points, dtype=float).reshape(-1, 3) * 10).astype(np.int64)

    shots = np.column_stack([scene.shots.first, scene.shots.last, scene.shots.hit.astype(np.int64),
                             dm(scene.shots.a), dm(scene.shots.b)])
    return {
        "mission": scene.mission,
        "fps": fps,
        "frameDt": scene.frame_dt,
        "fontPx": layout.font_px,
        "layout": {name: _rect(getattr(layout, name)) for name in ("header", "top", "side", "legend")},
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
             "radius": float(radius)}
            for name, colour, base, radius in zip(scene.team_names, scene.team_colour, scene.team_base,
                                                  scene.team_base_radius)
        ],
        "team": scene.team_index.tolist(),
        "kind": scene.kind,
        "t": np.round(scene.t, 3).tolist(),
        "pos": decimetres.reshape(scene.n_frames, -1).tolist(),
        "yaw": np.round(scene.yaw * 100).astype(np.int64).tolist(),
        "alive": ["".join(row) for row in alive],
        "shots": shots.tolist(),
        "kills": np.column_stack([scene.kills.first, dm(scene.kills.pos)]).tolist(),
        "collisions": np.column_stack([scene.collisions.first, dm(scene.collisions.pos)]).tolist(),
        "baseHits": np.column_stack([scene.base_hits.first, scene.base_hits.last, scene.base_hits.team]).tolist(),
    }


def _rect(rect: Rect) -> list[float]:
    return [rect.x, rect.y, rect.w, rect.h]
