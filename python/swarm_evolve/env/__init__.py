"""Multi-agent RL environments on the engine (PettingZoo's Parallel API): `swarm_evolve.env.ParallelEnv`.

Needs the `env` extra: `pip install .[env]` (pettingzoo, gymnasium)."""

try:
    import gymnasium  # noqa: F401
    import pettingzoo  # noqa: F401
except ImportError as error:  # one line naming the fix, not a traceback from deep inside an import
    raise ImportError(f"swarm_evolve.env needs the env extra (pettingzoo, gymnasium): pip install 'swarm-evolve[env]' "
                      f"({error})") from None

from swarm_evolve.env.parallel import ParallelEnv

__all__ = ["ParallelEnv"]
