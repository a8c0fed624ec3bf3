"""Multi-agent RL environments on the engine: `swarm_evolve.env.ParallelEnv` (PettingZoo's Parallel API),
made by `parallel_env(...)`, and the same env under the AEC API, `env(...)`.

Needs the `env` extra: `pip install .[env]` (pettingzoo, gymnasium)."""

try:
    import gymnasium  # noqa: F401
    import pettingzoo  # noqa: F401
except ImportError as error:  # one line naming the fix, not a traceback from deep inside an import
    raise ImportError(f"swarm_evolve.env needs the env extra (pettingzoo, gymnasium): pip install 'swarm-evolve[env]' "
                      f"({error})") from None

from pettingzoo.utils.conversions import parallel_to_aec

from swarm_evolve.env.events import DEATH_CAUSES
from swarm_evolve.env.parallel import ParallelEnv
from swarm_evolve.env.vector import VectorEnv


def parallel_env(mission, **kwargs) -> ParallelEnv:
    """`ParallelEnv(mission, **kwargs)`: the constructor name PettingZoo's environments use."""
    return ParallelEnv(mission, **kwargs)


def env(mission, **kwargs):
    """The env under PettingZoo's AEC API (agents act one at a time; the step runs when the last has acted):
    PettingZoo's `parallel_to_aec` of `ParallelEnv(mission, **kwargs)`."""
    return parallel_to_aec(ParallelEnv(mission, **kwargs))


__all__ = ["DEATH_CAUSES", "ParallelEnv", "VectorEnv", "env", "parallel_env"]
