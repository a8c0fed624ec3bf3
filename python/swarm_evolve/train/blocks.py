"""The run's optimizer over a layout: one optimizer for the whole vector, or one per block (issue #15).

Block settings come from the mission's `optimize` section (`blocks`) and from the config's `blocks`
mapping, the config's keys overriding the mission's. A setting names a block, or a weights entry's
policy to cover all its copies (`attack` for `attack@blue` and `attack@red`). Without any, the run is
one optimizer over the vector, exactly as before. With some, every block gets its own optimizer: the
named settings, else the run's `algo`, `sigma`, `lr` and `options`; all blocks share the population and
mirroring (the run's algorithm decides that, or `options.mirrored`), since they share their members.
"""

from __future__ import annotations

import inspect

from swarm_evolve.layout import Layout, WeightBlock
from swarm_evolve.mission.schema import BLOCK_ALGOS
from swarm_evolve.optim import OPTIMIZERS, Optimizer, make_optimizer
from swarm_evolve.optim.blockwise import Blockwise
from swarm_evolve.train.config import ConfigError, TrainConfig


def block_settings(layout: Layout, mission_blocks, config: TrainConfig) -> dict[str, dict]:
    """{block name: its settings} for the blocks that have any; a name no block answers to is an error."""
    selectors: dict[str, dict] = {}
    for spec in mission_blocks:
        selectors[spec.name] = {"algo": spec.algo, **({"sigma": spec.sigma} if spec.sigma is not None else {}),
                                **({"lr": spec.lr} if spec.lr is not None else {}), "options": dict(spec.options)}
    for name, given in config.blocks.items():
        merged = dict(selectors.get(name, {}))
        merged.update(given)
        merged["options"] = {**selectors.get(name, {}).get("options", {}), **given.get("options", {})}
        selectors[name] = merged
    known = {name: name for name in layout.names}
    for block in layout.blocks:
        if isinstance(block, WeightBlock) and "@" in block.name:
            known.setdefault(block.name.rpartition("@")[0], block.name)
    for name in selectors:
        if name not in known:
            raise ConfigError(f"blocks.{name}: the layout {layout.describe()} has no such block; expected one of "
                              + ", ".join(known))
    out = {}
    for block in layout.blocks:
        policy = block.name.rpartition("@")[0] if "@" in block.name else block.name
        chosen = selectors.get(block.name, selectors.get(policy))
        if chosen is not None:
            out[block.name] = chosen
    return out


def make_run_optimizer(layout: Layout, x0, mission_blocks, config: TrainConfig) -> Optimizer:
    settings = block_settings(layout, mission_blocks, config)
    if not settings:
        return _make(config.algo, x0, config.population, config.sigma, config.lr, config.options, config.algo)
    if config.algo not in BLOCK_ALGOS:  # the GA's and sep-CMA's members are not one seed per member
        raise ConfigError(f"blocks: per-block optimizers need the run's algo to be one of {', '.join(BLOCK_ALGOS)}, "
                          f"got {config.algo}")
    mirrored = config.options.get("mirrored", _default_mirrored(config.algo))
    parts, start = [], 0
    for block in layout.blocks:
        s = settings.get(block.name, {})
        algo = s.get("algo", config.algo)
        options = {**(config.options if algo == config.algo else {}), **s.get("options", {}), "mirrored": mirrored}
        where = f"blocks.{block.name}" if block.name in settings else config.algo
        parts.append((block.name, _make(algo, x0[start:start + block.size], config.population,
                                        float(s.get("sigma", config.sigma)), float(s.get("lr", config.lr)),
                                        options, where)))
        start += block.size
    try:
        return Blockwise(parts)
    except ValueError as error:
        raise ConfigError(f"blocks: {error}") from None


def _make(algo, x0, population, sigma, lr, options, where) -> Optimizer:
    try:
        return make_optimizer(algo, x0, population=population, sigma=sigma, lr=lr, **options)
    except ValueError as error:
        raise ConfigError(f"{where}: {error}") from None


def _default_mirrored(algo: str) -> bool:
    cls = OPTIMIZERS[algo]
    return bool(inspect.signature(cls.__init__).parameters["mirrored"].default)
