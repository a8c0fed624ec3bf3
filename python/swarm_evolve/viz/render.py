"""render(): one call from a replay (file or dict) to a GIF, MP4 or HTML file, chosen by the extension."""

from __future__ import annotations

import math
import numbers
import os
from pathlib import Path
from typing import Any, Mapping

from swarm_evolve.viz.errors import RenderError
from swarm_evolve.viz.replay import load_replay, validate_replay
from swarm_evolve.viz.scene import build_scene

SUPPORTED = (".gif", ".mp4", ".html", ".acmi")  # .acmi: Tacview; name.zip.acmi writes it zipped
DEFAULT_SIZE = (800, 600)
MIN_SIZE = (240, 180)  # below this the header and legend text no longer fit
MAX_SIZE = (4096, 4096)
MAX_DEFAULT_FPS = 50.0  # browsers and GIF viewers slow anything faster down to about this
# Below about this a replay stutters: a strided one (--every 5 at dt 0.1 is 2 frames/s in real time) plays
# faster than real time instead.
MIN_DEFAULT_FPS = 15.0
# A GIF frame lasts at most 655.35 s (a 16-bit count of 1/100 s), and faster than 1000 fps no format plays.
MIN_FPS = 1 / 655.35
MAX_FPS = 1000.0


def render(
    replay: str | os.PathLike | Mapping[str, Any],
    out_path: str | os.PathLike,
    fps: float | None = None,
    every: int = 1,
    size: tuple[int, int] | str | None = None,
    origin: tuple[float, float] | None = None,
) -> Path:
    """Draw a replay into out_path (.gif, .mp4, .html, or a Tacview .acmi / .zip.acmi) and return the path.

    replay: a replay .npz path, or a replay dict in the file layout. fps: output frames per second; None
    plays in real time (1 / (dt * every)) capped at 50, and a GIF or MP4 at least 15 frames/s. every: draw every k-th recorded step (frame stride),
    giving ceil(T / every) frames. size: (width, height) in pixels or "WxH"; None: DEFAULT_SIZE for a GIF or
    MP4, and an HTML player that fills the browser window it is opened in. origin: (latitude, longitude)
    in degrees of the replay's x = y = 0 in a Tacview recording (default: swarm_evolve.viz.tacview.DEFAULT_ORIGIN).

    Raises ReplayError for a bad replay, RenderError for a bad request (extension, size, fps, stride) or a
    missing or failing ffmpeg. The file is written under a temporary name and renamed at the end, so a failed
    render leaves any earlier file at out_path as it was.
    """
    out = Path(out_path)
    suffix = out.suffix.lower()
    if suffix not in SUPPORTED:
        raise RenderError(f"cannot write '{out}': unsupported extension '{out.suffix}', "
                          f"expected one of {', '.join(SUPPORTED)}")
    if size is not None:
        size = parse_size(size) if isinstance(size, str) else _check_size(size)
    if isinstance(every, bool) or not isinstance(every, numbers.Integral) or every < 1:
        raise RenderError(f"every (frame stride) must be a whole number >= 1, got {every!r}")
    if fps is not None and not (math.isfinite(fps) and MIN_FPS <= fps <= MAX_FPS):
        raise RenderError(f"fps must be a number in [{MIN_FPS:g}, {MAX_FPS:g}], got {fps!r}")
    ffmpeg = None
    if suffix == ".mp4":
        from swarm_evolve.viz.video import find_ffmpeg  # before loading anything: fail fast without ffmpeg
        ffmpeg = find_ffmpeg()

    if origin is not None:
        origin = check_origin(origin)
    data = validate_replay(replay) if isinstance(replay, Mapping) else load_replay(replay)
    if suffix == ".acmi":
        from swarm_evolve.viz.tacview import DEFAULT_ORIGIN, write_acmi
        return _replace(out, lambda partial: write_acmi(data, partial, int(every), origin or DEFAULT_ORIGIN,
                                                        zipped=out.name.lower().endswith(".zip.acmi")))
    scene = build_scene(data, int(every))
    if fps is None:  # the HTML player plays in replay time (it has a speed control); files get the floor
        floor = MIN_FPS if suffix == ".html" else MIN_DEFAULT_FPS
        fps = min(MAX_DEFAULT_FPS, max(floor, 1.0 / scene.frame_dt))


    def draw(partial: Path) -> None:
        if suffix == ".html":
            from swarm_evolve.viz.web import write_html
            write_html(scene, partial, fps, size)
        else:
            # Pillow is needed for raster output only, so HTML output and replay checks work without it.
            from swarm_evolve.viz.raster import FrameRenderer
            from swarm_evolve.viz.video import write_gif, write_mp4
            renderer = FrameRenderer(scene, *(size or DEFAULT_SIZE))
            if suffix == ".gif":
                write_gif(renderer, partial, fps)
            else:
                write_mp4(renderer, partial, fps, ffmpeg)

    return _replace(out, draw)


def _replace(out: Path, write) -> Path:
    """Runs write(partial) on a temporary name next to `out` and renames it to `out` when it succeeds."""
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = out.with_name(f".{out.name}.partial")
    try:
        write(partial)
        os.replace(partial, out)
    finally:
        partial.unlink(missing_ok=True)
    return out


def check_origin(origin) -> tuple[float, float]:
    """(latitude, longitude) in degrees, or "LAT,LON"; latitude within +-89 so longitudes stay defined."""
    if isinstance(origin, str):
        parts = origin.split(",")
        try:
            origin = tuple(float(p) for p in parts)
        except ValueError:
            origin = ()
        if len(origin) != 2:
            raise RenderError(f"origin must look like LAT,LON in degrees (e.g. 36,-125), got '{','.join(parts)}'")
    lat, lon = (float(v) for v in origin)
    if not (math.isfinite(lat) and math.isfinite(lon) and -89.0 <= lat <= 89.0 and -180.0 <= lon <= 180.0):
        raise RenderError(f"origin latitude must be in [-89, 89] and longitude in [-180, 180], got {lat:g},{lon:g}")
    return lat, lon


def parse_size(text: str) -> tuple[int, int]:
    """'800x600' -> (800, 600), checked against MIN_SIZE and MAX_SIZE."""
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.strip().isdigit() for p in parts):
        raise RenderError(f"size must look like WIDTHxHEIGHT (e.g. 800x600), got '{text}'")
    return _check_size((int(parts[0]), int(parts[1])))


def _check_size(size) -> tuple[int, int]:
    width, height = (int(v) for v in size)
    if not (MIN_SIZE[0] <= width <= MAX_SIZE[0] and MIN_SIZE[1] <= height <= MAX_SIZE[1]):
        raise RenderError(f"size {width}x{height} is out of range: width {MIN_SIZE[0]}..{MAX_SIZE[0]}, "
                          f"height {MIN_SIZE[1]}..{MAX_SIZE[1]} pixels")
    return width, height
