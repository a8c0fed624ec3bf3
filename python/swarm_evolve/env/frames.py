"""`render()` for the env: the episode so far, recorded as the engine records a replay, drawn by the replay
viewer's own frame renderer (swarm_evolve.viz), so an env frame looks like a frame of `swarm-replay`."""

from __future__ import annotations

import numpy as np

from swarm_evolve.replay import build_replay
from swarm_evolve.viz.raster import FrameRenderer
from swarm_evolve.viz.replay import validate_replay
from swarm_evolve.viz.scene import build_scene


class FrameRecorder:
    """Keeps every step's state and events (only when rendering is on: it costs a copy per step)."""

    def __init__(self, mission, model, size: tuple[int, int]):
        self._mission, self._model = mission, model
        self._size = size
        self._columns: dict[str, list] = {}
        self._events: list = []

    def reset(self, episode) -> None:
        self._columns = {"t": [], "pos": [], "vel": [], "att": [], "alive": [], "score": []}
        self._events = []
        self.record(episode, [])

    def record(self, episode, events: list) -> None:
        columns = self._columns
        columns["t"].append(episode.time)
        for key in ("pos", "vel", "att", "alive"):
            columns[key].append(getattr(episode, key).copy())
        teams = episode.result().teams  # the metric's score now, as the engine's recorder keeps it
        columns["score"].append([teams[team.name].score for team in self._mission.teams])
        self._events.extend(events)

    def frame(self) -> np.ndarray:
        """The latest state as an (height, width, 3) uint8 image."""
        raw = {key: np.asarray(values) for key, values in self._columns.items()}
        raw["events"] = self._events
        replay = build_replay(self._mission, self._model.agent_team, self._model.agent_kind, raw)
        scene = build_scene(validate_replay(replay, "<env>"))
        width, height = self._size
        return np.asarray(FrameRenderer(scene, width, height).frame(scene.n_frames - 1).convert("RGB"))
