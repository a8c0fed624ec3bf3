"""Training a mission's policy: `Trainer(TrainConfig(...)).run()`, which `swarm-evolve` wraps; both teams at
once with `train.coevolve.Coevolver`. Both are one loop over sides (train/loop.py)."""

from swarm_evolve.train.config import ConfigError, TrainConfig
from swarm_evolve.train.loop import COLUMNS, TIMING_COLUMNS, Trainer, TrainError

__all__ = ["COLUMNS", "ConfigError", "TIMING_COLUMNS", "TrainConfig", "TrainError", "Trainer"]
