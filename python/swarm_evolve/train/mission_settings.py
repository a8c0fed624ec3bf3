"""The settings a mission's `optimize` section resolves for a solo run, recorded in the run's config.

config.json records every value a run used, so that the run folder resumes and compares as the run it was
when a default moves later (docs/tuning.md). Two come from the mission rather than the command line:

- a mission block naming another algorithm than the run's (`optimize.blocks`, `algo: cem`) takes that
  algorithm's tuned options (its DEFAULTS beyond σ and lr) unless it gives them; they are recorded in the
  config's `blocks` entry of that name, which block_settings merges over the mission's;
- a novelty run's behaviour characterisation: `--option behaviour=`, else the mission's
  `optimize.behaviour`, else the algorithm's default; recorded in `options`.

A run folder whose config.json was written before these were recorded ran with the values of its time:
UNRECORDED_DEFAULTS for a block's options; for the behaviour, nothing is filled in, and the checkpoint's
archive tells a run started with another BC (Training._check_archive).
"""

from __future__ import annotations

import dataclasses

from swarm_evolve.mission import MissionSpec
from swarm_evolve.optim import OPTIMIZERS
from swarm_evolve.optim.base import option_names
from swarm_evolve.optim.behaviour import DEFAULT_BEHAVIOUR
from swarm_evolve.train.config import UNRECORDED_DEFAULTS, TrainConfig, tuned_options


def mission_behaviour(mission: MissionSpec) -> str:
    """The behaviour characterisation the mission's optimize section names; "" where it names none."""
    return mission.optimize.behaviour if mission.optimize is not None else ""


def record_mission_settings(config: TrainConfig, mission: MissionSpec, stored: dict | None) -> TrainConfig:
    """`config` with the mission's resolved settings recorded; `stored` is the run folder's config.json
    (None for a new folder)."""
    stored_blocks = None if stored is None else stored.get("blocks") or {}
    blocks = with_mission_block_options(config.blocks, config.algo, mission, stored_blocks)
    options = config.options
    cls = OPTIMIZERS.get(config.algo)
    stored_options = (stored or {}).get("options")
    written_before = stored is not None and not (isinstance(stored_options, dict) and "behaviour" in stored_options)
    if cls is not None and "behaviour" in option_names(cls) and "behaviour" not in options and not written_before:
        options = {**options, "behaviour": mission_behaviour(mission) or DEFAULT_BEHAVIOUR}
    return dataclasses.replace(config, blocks=blocks, options=options)


def with_mission_block_options(blocks: dict, run_algo: str, mission: MissionSpec, stored_blocks: dict | None) -> dict:
    """`blocks` (a config's mapping) with the options of each mission block that names another algorithm
    than `run_algo` and does not give them: that algorithm's tuned options, or, where the run folder's
    stored blocks (`stored_blocks`; None: a new folder) have no entry for the block, the values of the time
    before they were recorded. The folder check fills a stored config the same way, so both sides compare."""
    out = dict(blocks)
    for spec in mission.optimize.blocks if mission.optimize is not None else ():
        given = out.get(spec.name, {})
        # A block of the run's own algorithm takes the run's options, which `options` records already; one
        # whose algorithm the config's entry names was recorded by check().
        if spec.algo == run_algo or not isinstance(given, dict) or "algo" in given:
            continue
        written_before = stored_blocks is not None and not isinstance(stored_blocks.get(spec.name), dict)
        values = {**tuned_options(spec.algo), **(UNRECORDED_DEFAULTS.get(spec.algo, {}) if written_before else {})}
        given_options = given.get("options", {})
        chosen = {**dict(spec.options), **given_options}
        missing = {k: v for k, v in values.items() if k not in chosen}
        if missing:
            out[spec.name] = {**given, "options": {**missing, **given_options}}
    return out


def with_stored_block_options(stored_blocks: dict, run_algo: str, mission: MissionSpec) -> dict:
    """A stored config's `blocks` filled as its run resolved them (with_mission_block_options): an entry
    missing there was written before block options were recorded."""
    return with_mission_block_options(stored_blocks, run_algo, mission, stored_blocks)
