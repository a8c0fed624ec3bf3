"""Training settings: one dataclass, filled from the CLI or a YAML file with the same keys, checked up
front so a bad hyperparameter is an error before any episode runs."""

from __future__ import annotations

import dataclasses
import json
import os
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from swarm_evolve.mission.schema import BLOCK_ALGOS
from swarm_evolve.evaluate import BACKENDS
from swarm_evolve.optim import OPTIMIZERS

SETTING_KEYS = ("algo", "sigma", "lr", "options")  # of one block (blockwise optimization, train/blocks.py)


class ConfigError(ValueError):
    """A training setting is invalid; the message names the key and what was expected."""


class TrainError(ValueError):
    """The run cannot start: the mission, the folder or the settings do not allow it."""


def machine_cores() -> int:
    """The cores this process may run on (its CPU affinity, which containers and taskset narrow)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@dataclass(frozen=True)
class TrainConfig:
    mission: str
    out: str
    algo: str = "es"
    iterations: int = 100
    population: int = 300           # N (the paper's, Sec. IV-A)
    sigma: float | None = None      # σ; None: the algorithm's default (its class's DEFAULTS)
    lr: float | None = None         # ES's (and NS/NSR-ES's) α, CEM's smoothing, GASS's step, GA's T/N; None: default
    workers: int = field(default_factory=machine_cores)
    seed: int = 0                   # the run seed: every noise and episode seed derives from it
    episodes_per_sample: int = 1    # m
    test_every: int = 10            # 0: no test evaluations
    test_episodes: int = 10
    policy: str = ""                # which policy block to train; default: the mission's only one
    team: str = ""                  # whose score is the fitness; default: the only team running the policy
    init: str | dict = ""           # policy or member file to start from ({team: file} co-evolving); "": seeded
    overrides: tuple[str, ...] = ()
    options: dict = field(default_factory=dict)  # algorithm-specific options, e.g. {"elite_frac": 0.1}
    blocks: dict = field(default_factory=dict)   # per-block settings, {name: {algo, sigma, lr, options}}
    backend: str = "local"          # who runs the episodes: local (processes here) or ray
    address: str = ""               # ray: a running cluster ("auto" or HOST:PORT); "": start a local instance
    deadline: float = 0.0           # ray: seconds after which an iteration goes on without stragglers; 0: never

    # Keys that may differ between a run and its resumption without making it a different run: the test
    # cadence changes which means are tested (and so best.npz), never the optimizer's path. The mission's
    # path may change (a run folder moved or cloned elsewhere); its content may not, which resuming checks
    # against the run folder's mission.yaml (train/folder_check.py).
    RESUMABLE = ("iterations", "workers", "out", "mission", "test_every", "backend", "address", "deadline")

    def identity(self) -> dict:
        """What makes two runs the same run."""
        d = dataclasses.asdict(self)
        for key in self.RESUMABLE:
            d.pop(key)
        d["overrides"] = list(d["overrides"])
        return d

    def to_dict(self) -> dict:
        d = dataclasses.asdict(self)
        d["overrides"] = list(d["overrides"])
        return d


_POSITIVE_INT = ("iterations", "population", "workers", "episodes_per_sample", "test_episodes")


def check(config: TrainConfig) -> TrainConfig:
    if config.algo == "sep_cma" and config.algo not in OPTIMIZERS:
        raise ConfigError("algo: sep_cma needs pycma; install it with: pip install cma "
                          "(or pip install 'swarm-evolve[cma]')")
    if config.algo not in OPTIMIZERS:
        raise ConfigError(f"algo: unknown algorithm '{config.algo}'; expected one of {', '.join(OPTIMIZERS)}")
    for key in _POSITIVE_INT:
        value = getattr(config, key)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"{key}: expected a positive integer, got {value!r}")
    defaults = OPTIMIZERS[config.algo].DEFAULTS
    # Filled in here, so config.json and a run's identity hold the values the run used.
    config = dataclasses.replace(config, **{k: defaults[k] for k in ("sigma", "lr") if getattr(config, k) is None})
    for key in ("sigma", "lr"):
        value = getattr(config, key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise ConfigError(f"{key}: expected a number > 0, got {value!r}")
    if isinstance(config.test_every, bool) or not isinstance(config.test_every, int) or config.test_every < 0:
        raise ConfigError(f"test_every: expected an integer >= 0, got {config.test_every!r}")
    if isinstance(config.seed, bool) or not isinstance(config.seed, int) or config.seed < 0:
        raise ConfigError(f"seed: expected a non-negative integer, got {config.seed!r}")
    if config.backend not in BACKENDS:
        raise ConfigError(f"backend: unknown backend '{config.backend}'; expected one of {', '.join(BACKENDS)}")
    if isinstance(config.deadline, bool) or not isinstance(config.deadline, (int, float)) or not config.deadline >= 0:
        raise ConfigError(f"deadline: expected a number of seconds >= 0, got {config.deadline!r}")
    if not isinstance(config.address, str):
        raise ConfigError(f"address: expected auto or HOST:PORT, got {config.address!r}")
    for key in ("address", "deadline"):
        if getattr(config, key) and config.backend != "ray":
            raise ConfigError(f"{key}: only the ray backend takes it; add --backend ray")
    if not isinstance(config.init, str) and not (isinstance(config.init, dict) and all(
            isinstance(k, str) and isinstance(v, str) and k and v for k, v in config.init.items())):
        raise ConfigError(f"init: expected a policy or member file, or for co-evolution a mapping of teams to "
                          f"files, got {config.init!r}")
    if not isinstance(config.options, dict):
        raise ConfigError(f"options: expected a mapping of algorithm options, got {config.options!r}")
    # The tuned options are recorded too, so that a run's config.json keeps the values it ran with when a
    # later grid moves a default (docs/tuning.md).
    config = dataclasses.replace(config, options={**tuned_options(config.algo), **config.options})
    check_block_settings(config.blocks)
    config = dataclasses.replace(config, blocks={name: _with_tuned_options(given) for name, given in config.blocks.items()})
    # An absolute mission path keeps a run the same run when it is resumed from another directory.
    return dataclasses.replace(config, mission=str(Path(config.mission).resolve()))


def tuned_options(algo: str) -> dict:
    """The algorithm's options that a grid chose (its DEFAULTS beyond σ and lr)."""
    return {k: v for k, v in OPTIMIZERS[algo].DEFAULTS.items() if k not in ("sigma", "lr")}


def _with_tuned_options(block: dict) -> dict:
    """A block naming its own algorithm, with that algorithm's tuned options recorded as the run's are."""
    if "algo" not in block:  # the run's algorithm, whose options the run's `options` already record
        return block
    return {**block, "options": {**tuned_options(block["algo"]), **block.get("options", {})}}


def check_block_settings(blocks: object) -> None:
    """The config's `blocks` mapping: {name: {algo, sigma, lr, options}}, each value of the right type."""
    if not isinstance(blocks, dict):
        raise ConfigError(f"blocks: expected a mapping of block names to settings, got {blocks!r}")
    for name, given in blocks.items():
        if not isinstance(given, dict):
            raise ConfigError(f"blocks.{name}: expected a mapping with some of {', '.join(SETTING_KEYS)}")
        for key, value in given.items():
            where = f"blocks.{name}.{key}"
            if key not in SETTING_KEYS:
                raise ConfigError(f"{where}: unknown key; expected one of {', '.join(SETTING_KEYS)}")
            if key == "algo" and value not in BLOCK_ALGOS:
                raise ConfigError(f"{where}: '{value}' cannot share a population; expected one of "
                                  f"{', '.join(BLOCK_ALGOS)}")
            if key in ("sigma", "lr") and (isinstance(value, bool) or not isinstance(value, (int, float))
                                           or not value > 0):
                raise ConfigError(f"{where}: expected a number > 0, got {value!r}")
            if key == "options" and not isinstance(value, dict):
                raise ConfigError(f"{where}: expected a mapping of algorithm options, got {value!r}")


def from_mapping(values: dict, source: str) -> TrainConfig:
    names = {f.name for f in dataclasses.fields(TrainConfig)}
    unknown = sorted(set(values) - names)
    if unknown:
        import difflib

        close = difflib.get_close_matches(unknown[0], names, n=1)
        hint = f" (did you mean '{close[0]}'?)" if close else ""
        raise ConfigError(f"{source}: unknown key '{unknown[0]}'; expected one of {', '.join(sorted(names))}{hint}")
    for key in ("mission", "out"):
        if not values.get(key):
            raise ConfigError(f"{source}: missing '{key}'")
    values = dict(values)
    values["overrides"] = tuple(values.get("overrides") or ())
    values["options"] = dict(values.get("options") or {})
    values["blocks"] = values.get("blocks") or {}
    if isinstance(values.get("sigma"), int):
        values["sigma"] = float(values["sigma"])
    for key in ("lr", "deadline"):
        if isinstance(values.get(key), int) and not isinstance(values.get(key), bool):
            values[key] = float(values[key])
    return check(TrainConfig(**values))


# Tuned options that config.json did not record before the N = 300 grid (issue #31) made them defaults that
# can move, with the values every run of that time used: a stored config without one ran with this value.
UNRECORDED_DEFAULTS = {"cem": {"elite_frac": 0.2}, "gass": {"beta": 4.0}}


def as_recorded_today(stored: dict) -> dict:
    """A stored config.json's settings with the tuned options it did not record filled in as they were
    then (UNRECORDED_DEFAULTS), for the run's algorithm and for each block naming its own, so an older run
    folder resumes and compares as the run it was."""
    def filled(algo: object, settings: dict) -> dict:
        options = settings.get("options", {})
        if not isinstance(options, dict) or not isinstance(algo, str):
            return settings
        missing = {k: v for k, v in UNRECORDED_DEFAULTS.get(algo, {}).items() if k not in options}
        return {**settings, "options": {**missing, **options}} if missing else settings

    out = filled(stored.get("algo", "es"), stored)
    blocks = stored.get("blocks")
    if isinstance(blocks, dict):
        out = {**out, "blocks": {name: filled(block.get("algo"), block) if isinstance(block, dict) and "algo" in block
                                 else block for name, block in blocks.items()}}
    return out


def resume_values(given: dict, out: str | Path) -> dict:
    """The settings to resume the run in `out` with: its config.json, with the settings given now on top.
    So `--resume` needs only what changes; a given setting that is not resumable and differs makes the
    run folder check name it."""
    path = Path(out) / "config.json"
    try:
        stored = json.loads(path.read_text())
    except FileNotFoundError:
        return given
    except (OSError, ValueError) as error:
        raise ConfigError(f"{path} is unreadable ({error}); start the run again in another --out") from None
    if not isinstance(stored, dict):
        raise ConfigError(f"{path}: expected a mapping of training settings")
    return {**as_recorded_today(stored), **given}


def read_yaml(path: str | Path) -> dict:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text())
    except OSError as error:
        raise ConfigError(f"{path}: cannot read the config file ({error.strerror})") from None
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f"{path}:{mark.line + 1}" if mark else str(path)
        raise ConfigError(f"{where}: malformed YAML: {getattr(error, 'problem', error)}") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping of training settings")
    return data
