"""Replays and their rendering: load and check replay files, draw them as GIF, MP4 or an HTML player.

Pure Python over numpy (Pillow for GIF/MP4, ffmpeg for MP4); it does not need the compiled engine.
"""

from swarm_evolve.viz.errors import RenderError, ReplayError
from swarm_evolve.viz.render import SUPPORTED, render
from swarm_evolve.replay_format import FORMAT_VERSION
from swarm_evolve.viz.replay import load_replay, validate_replay
from swarm_evolve.viz.synthetic import make_synthetic_replay

__all__ = [
    "FORMAT_VERSION",
    "RenderError",
    "ReplayError",
    "SUPPORTED",
    "load_replay",
    "make_synthetic_replay",
    "render",
    "validate_replay",
]
