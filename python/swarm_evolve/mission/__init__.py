"""Mission files: one schema, two syntaxes (XML in a SCRIMMAGE-like layout, and YAML)."""

from __future__ import annotations

from pathlib import Path

from swarm_evolve.errors import MissionError
from swarm_evolve.mission.overrides import apply_overrides
from swarm_evolve.mission.source import read_source
from swarm_evolve.mission.spec import (EntitySpec, GainSpec, MissionSpec, OptimizeSpec, PluginSpec, PolicySpec, RunSpec,
                                SpawnSpec, TeamSpec, WeightsSpec)
from swarm_evolve.mission.fields import Context
from swarm_evolve.mission.validate import build_spec

__all__ = ["load_mission", "MissionSpec", "MissionError", "EntitySpec", "PluginSpec", "PolicySpec", "RunSpec",
           "SpawnSpec", "TeamSpec", "OptimizeSpec", "WeightsSpec", "GainSpec"]


def load_mission(path: str | Path, overrides: list[str] | dict | None = None) -> MissionSpec:
    """Reads, overrides and validates a mission file; raises MissionError on any problem.

    `overrides` is a list of "key.path=value" strings, or a dict {"key.path": value}.
    """
    file = str(path)
    tree, lines = read_source(path)
    if isinstance(overrides, dict):
        overrides = [f"{k}={v}" for k, v in overrides.items()]
    located = apply_overrides(tree, list(overrides or []), file)
    return build_spec(Context(file, lines, located), tree)
