"""What `swarm-evolve` prints before its first episode: every setting the run resolved, so a mistyped or
defaulted value shows before hours are spent on it (as Stable-Baselines3 and EvoTorch log their
configuration at start-up). `--quiet` hides it."""

from __future__ import annotations

import inspect


def algorithm_settings(algo: str, population: int, sigma: float, lr: float, options: dict) -> str:
    """`es: N 300, sigma 0.01, lr 0.01, mirrored True, ...`: every constructor option, given or default."""
    from swarm_evolve.optim import OPTIMIZERS
    from swarm_evolve.optim.base import option_names

    params = inspect.signature(OPTIMIZERS[algo].__init__).parameters
    values = {k: options.get(k, params[k].default) for k in option_names(OPTIMIZERS[algo])
              if k not in ("population", "sigma", "lr") and (k in options or
                                                              params[k].default is not inspect.Parameter.empty)}
    rest = "".join(f", {k} {v}" for k, v in values.items())
    return f"{algo}: N {population}, sigma {sigma:g}, lr {lr:g}{rest}"


def _common_lines(config, resuming: bool) -> list[str]:
    per_iteration = config.population * config.episodes_per_sample
    start = "; resuming from the run folder's checkpoint" if resuming else ""
    every = "every iteration" if config.test_every == 1 else f"every {config.test_every} iterations"
    tests = (f"the mean {every}, on {config.test_episodes} episodes"
             if config.test_every else "none (best.npz is the mean after the best training median)")
    backend = config.backend + (f" at {config.address}" if config.address else "") + \
        (f", deadline {config.deadline:g} s" if config.deadline else "")
    return [f"  episodes   {per_iteration} per iteration (N {config.population} x m {config.episodes_per_sample}), "
            f"{config.iterations} iterations: {per_iteration * config.iterations} in all{start}",
            f"  workers    {config.workers} on backend {backend}",
            f"  tests      {tests}",
            f"  run folder {config.out}"]


def _mission_line(config, mission) -> str:
    overrides = f", overrides {' '.join(config.overrides)}" if config.overrides else ""
    return f"  mission    {mission.name} ({config.mission}{overrides}), seed {config.seed}"


def trainer_summary(trainer, resuming: bool = False) -> str:
    """A single-team run: its mission, what it trains (blocks and their sizes), the algorithm with every
    setting (per block where blocks have their own), the episodes, workers, tests and the run folder."""
    from swarm_evolve.train.blocks import block_settings

    config, layout = trainer.config, trainer.target.layout
    blocks = trainer.mission.optimize.blocks if trainer.mission.optimize is not None else ()
    own = block_settings(layout, blocks, config)
    lines = ["swarm-evolve: training", _mission_line(config, trainer.mission),
             f"  trains     {layout.describe()}: {layout.size} parameters, fitness of team {trainer.target.team}",
             f"  algorithm  {algorithm_settings(config.algo, config.population, config.sigma, config.lr, config.options)}"]
    for block in layout.blocks if own else ():
        s = own.get(block.name, {})
        algo = s.get("algo", config.algo)
        options = {**(config.options if algo == config.algo else {}), **s.get("options", {})}
        lines.append(f"    block {block.name}[{block.size}]: "
                     + algorithm_settings(algo, config.population, float(s.get("sigma", config.sigma)),
                                          float(s.get("lr", config.lr)), options))
    lines.extend(_common_lines(config, resuming))
    return "\n".join(lines)


def coevolver_summary(coevolver, resuming: bool = False) -> str:
    """A co-evolution run: both teams' networks and sizes, the shared algorithm, the opponent pool."""
    config, pool = coevolver.config.train, coevolver.config.pool
    trains = "; ".join(f"team {side.team}: {side.layout.describe()}" for side in coevolver.sides)
    pool_line = (f"  pool       p {pool.prob:g}, a snapshot every {pool.every} iterations, {pool.size} kept, "
                 f"{pool.sampling} sampling" if pool.prob > 0 else "  pool       none (each plays the other's "
                                                                     "current samples)")
    lines = ["swarm-evolve: co-evolution", _mission_line(config, coevolver.mission), f"  trains     {trains}",
             f"  algorithm  {algorithm_settings(config.algo, config.population, config.sigma, config.lr, config.options)}"
             " (one optimizer per team)", pool_line]
    lines.extend(_common_lines(config, resuming))
    return "\n".join(lines)
