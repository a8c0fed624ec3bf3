"""Evaluating members: episode jobs, the pure `run_jobs`, the `Evaluator` protocol and its pools (a process
pool here; `swarm_evolve.evaluate.ray_pool.RayPool`, imported on demand since Ray is optional)."""

from swarm_evolve.evaluate.backends import BACKENDS, open_evaluator
from swarm_evolve.evaluate.context import EvaluationContext, rollout, run_job, run_jobs
from swarm_evolve.evaluate.jobs import (ChainMember, Distribution, EpisodeJob, ExplicitMember, Member, Opponent,
                                 SampleResult, SeededMember, population_distribution, population_jobs,
                                 population_members)
from swarm_evolve.evaluate.errors import EvaluatorError
from swarm_evolve.evaluate.local import LocalPool
from swarm_evolve.evaluate.protocol import Evaluator
from swarm_evolve.evaluate.vectors import score_vectors
from swarm_evolve.evaluate.seeds import (episode_seeds, match_seeds, noise_seed_sequence, pool_generator,
                                  team_noise_seed_sequence, test_seeds)

__all__ = ["BACKENDS", "ChainMember", "Distribution", "EpisodeJob", "EvaluationContext", "Evaluator",
           "EvaluatorError", "ExplicitMember", "LocalPool", "Member", "Opponent", "SampleResult", "SeededMember",
           "episode_seeds", "match_seeds", "noise_seed_sequence", "open_evaluator", "pool_generator",
           "population_distribution", "population_jobs", "population_members", "rollout", "run_job", "run_jobs",
           "score_vectors", "team_noise_seed_sequence", "test_seeds"]
