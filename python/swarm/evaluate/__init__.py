"""Evaluating populations of policy parameters: a local process pool (Ray for many machines later)."""

from swarm.evaluate.local import LocalPool, SampleResult
from swarm.evaluate.seeds import episode_seeds, noise_seed_sequence, test_seeds

__all__ = ["LocalPool", "SampleResult", "episode_seeds", "noise_seed_sequence", "test_seeds"]
