"""swarm: a plugin-based simulator of UAV swarm combat, and trainers for its shared neural policy.

The top-level names are imported lazily so that pure-Python parts (``swarm_evolve.optim``, ``swarm_evolve.viz``) load
without the compiled engine, e.g. in a lightweight analysis environment.
"""

from importlib import import_module

__version__ = "0.1.0"

_LAZY = {
    "MissionError": "swarm_evolve.errors",
    "load_mission": "swarm_evolve.mission",
    "MissionSpec": "swarm_evolve.mission",
    "Simulator": "swarm_evolve.sim",
    "EpisodeResult": "swarm_evolve.sim",
    "Episode": "swarm_evolve.episode",
    "plugins": "swarm_evolve.registry",
}

__all__ = sorted(_LAZY) + ["__version__"]


def __getattr__(name):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'swarm_evolve' has no attribute {name!r}")
    return getattr(import_module(module), name)
