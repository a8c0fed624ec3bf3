"""Writing rendered frames as an animated GIF (Pillow only) or an MP4 (frames piped into ffmpeg)."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from pathlib import Path

from PIL import Image

from swarm_evolve.viz import scene as style
from swarm_evolve.viz.errors import RenderError
from swarm_evolve.viz.raster import FrameRenderer


def find_ffmpeg() -> str:
    """Path of the ffmpeg binary, or a RenderError that says what works without it."""
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        raise RenderError("ffmpeg is needed for MP4 output but was not found on PATH (install it, e.g. "
                          "apt-get install ffmpeg); GIF (.gif) and HTML (.html) output work without it")
    return ffmpeg


def write_gif(renderer: FrameRenderer, path: Path, fps: float) -> None:
    palette = _palette(renderer)
    # One fixed palette for every frame: colours do not flicker between frames, and mapping to a given
    # palette is much cheaper than choosing a new one per frame.
    frames = (renderer.frame(f).quantize(palette=palette, dither=Image.Dither.NONE)
              for f in range(renderer.scene.n_frames))
    first = next(frames)
    first.save(path, format="GIF", save_all=True, append_images=frames,
               duration=max(10, round(1000 / fps)), loop=0)


def write_mp4(renderer: FrameRenderer, path: Path, fps: float, ffmpeg: str) -> None:
    width, height = renderer.layout.width, renderer.layout.height
    command = [
        ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
        "-f", "rawvideo", "-pix_fmt", "rgb24", "-s", f"{width}x{height}", "-r", f"{fps:g}", "-i", "-",
        # H.264 in yuv420p (what players accept) needs even dimensions.
        "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
        "-movflags", "+faststart", "-f", "mp4", str(path),
    ]
    # stderr goes to a file, not a pipe: ffmpeg could fill a pipe nobody reads while we block writing stdin.
    with tempfile.TemporaryFile() as log:
        process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=log)
        try:
            for f in range(renderer.scene.n_frames):
                process.stdin.write(renderer.frame(f).tobytes())
        except BrokenPipeError:
            pass  # ffmpeg quit early; its exit status and log below say why
        finally:
            try:
                process.stdin.close()
            except BrokenPipeError:
                pass
            code = process.wait()
        if code != 0:
            log.seek(0)
            message = log.read().decode(errors="replace").strip().splitlines()
            detail = message[-1] if message else "no message"
            raise RenderError(f"ffmpeg failed (exit code {code}) writing {path}: {detail}")


def _palette(renderer: FrameRenderer) -> Image.Image:
    """A 256-colour palette: every fixed drawing colour exactly (shots, markers and team colours stay true
    and testable), the rest chosen by median cut from the first frame (text edges, tints, the colormap)."""
    fixed = [style.BACKGROUND, style.PANEL, style.BORDER, style.GRID, style.MUTED, style.TEXT, style.GROUND,
             style.SHOT_HIT, style.SHOT_MISS, style.KILL, style.COLLISION, style.BASE_FLASH]
    fixed += [tuple(int(c) for c in colour) for colour in renderer.scene.team_colour][:128]
    free = 256 - len(fixed)
    rest = renderer.frame(0).quantize(colors=free, method=Image.Quantize.MEDIANCUT).getpalette()[: 3 * free]
    palette = Image.new("P", (1, 1))
    palette.putpalette([c for colour in fixed for c in colour] + rest)
    return palette
