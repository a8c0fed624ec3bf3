"""Whether a run folder may take this run: nothing there yet, or this same run to resume (the same
settings but the resumable ones, and the same mission content, wherever its file is now)."""

from __future__ import annotations

import json
from pathlib import Path

from swarm_evolve.errors import MissionError
from swarm_evolve.mission import MissionSpec, load_mission
from swarm_evolve.mission.dump import dump_yaml
from swarm_evolve.train import run_folder as rf
from swarm_evolve.train.config import TrainConfig, TrainError, as_recorded_today
from swarm_evolve.train.mission_settings import with_stored_block_options


def stored_config(folder: Path) -> dict | None:
    """The settings in the run folder's config.json; None where there is none."""
    config_path = folder / rf.CONFIG
    if not config_path.exists():
        return None
    try:
        stored = json.loads(config_path.read_text())
    except (OSError, ValueError) as error:
        raise TrainError(f"{config_path} is unreadable ({error}); start the run again in another --out") from None
    if not isinstance(stored, dict):
        raise TrainError(f"{config_path} holds no mapping of training settings; start the run again in another --out")
    return stored


def prepare_folder(folder: Path, config: TrainConfig, resume: bool, mission: MissionSpec) -> None:
    """Checks that `folder` holds this run (to resume) or nothing yet: the same settings but the resumable
    ones, and the same mission content (wherever its file is now). Temporary files of a write a kill
    interrupted and the lock file do not count: a folder holding only those (or nothing) is a run killed
    before it wrote its config, so `--resume` starts it."""
    stored = stored_config(folder)
    if stored is not None:
        recorded = dict(as_recorded_today(stored))
        # A solo run (a TrainConfig; co-evolution takes no mission blocks) records its mission blocks' options.
        blocks, algo = recorded.get("blocks") or {}, recorded.get("algo", "es")
        if isinstance(config, TrainConfig) and isinstance(blocks, dict) and isinstance(algo, str):
            filled = with_stored_block_options(blocks, algo, mission)
            if filled != blocks:
                recorded["blocks"] = filled
        stored_identity = {k: v for k, v in recorded.items() if k not in config.RESUMABLE}
        differing = sorted(k for k in set(stored_identity) | set(config.identity())
                           if stored_identity.get(k) != config.identity().get(k))
        if differing:
            changes = "; ".join(f"{k}: {stored_identity.get(k)!r} there, {config.identity().get(k)!r} now"
                                for k in differing)
            raise TrainError(f"{folder} already holds a different run (it differs in: {changes}); only "
                             f"{', '.join(k for k in TrainConfig.RESUMABLE if k not in ('out', 'mission'))} "
                             f"may change when resuming; drop the others or choose another --out")
        check_same_mission(folder, config, mission)
        if not resume:
            raise TrainError(f"{folder} already holds this run; pass --resume to continue it")
    elif not folder.exists():
        if resume:
            raise TrainError(f"{folder} does not exist, so there is no run to resume; start it without --resume")
    elif not folder.is_dir():
        raise TrainError(f"{folder} is a file, not a run folder; choose another --out")
    elif any(not rf.is_bookkeeping(p) for p in folder.iterdir()):
        what = "holds no run to resume (no config.json)" if resume else "is not empty and holds no run"
        raise TrainError(f"{folder} {what}; choose another --out")


def check_same_mission(folder: Path, config: TrainConfig, mission: MissionSpec) -> None:
    """The run in `folder` was trained on the mission (overrides applied) that `config` names now, as its
    mission.yaml records it. The record is read by today's schema before comparing, so a field added since
    (at its default) is no difference. A run killed before writing mission.yaml has nothing to compare."""
    stored_path = folder / rf.MISSION
    if not stored_path.exists():
        return
    try:
        stored = dump_yaml(load_mission(stored_path)).splitlines()
    except MissionError as error:
        raise TrainError(f"the run's record of its mission cannot be read: {error}; start the run again in "
                         f"another --out") from None
    now = dump_yaml(mission).splitlines()
    if stored != now:
        line = next((i for i, (a, b) in enumerate(zip(stored, now)) if a != b), min(len(stored), len(now)))
        there = stored[line].strip() if line < len(stored) else "(nothing)"
        here = now[line].strip() if line < len(now) else "(nothing)"
        raise TrainError(f"{folder} was trained on another mission than {config.mission} with its overrides "
                         f"(its {rf.MISSION}): '{there}' there, '{here}' now; resume it with the mission it "
                         f"was trained on, or choose another --out")
