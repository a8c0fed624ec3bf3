"""Black-box optimizers of a flat parameter vector (fitness maximized), with one ask/tell interface.

ES (Fan et al. 2018 Alg. 2), CEM, GASS (Alg. 1), the Deep GA (Such et al. 2017), NS-ES and NSR-ES (Conti
et al. 2018) and, when pycma is installed, sep-CMA-ES. Members are θ_i = μ + σ ⊙ (s_i ε_i) with ε_i regenerated
from an integer seed, so workers receive seeds, not vectors; a GA genome is a chain of such seeds
(ChainPopulation).
"""

from .base import Optimizer
from .cem import CEM
from .es import ES
from .ga import GA
from .gass import GASS
from .novelty import NSES, NSRES, NoveltyES
from .population import ChainPopulation, ExplicitPopulation, Population, make_chain_member, make_member, make_noise
from .registry import OPTIMIZERS, make_optimizer
from .shaping import centered_ranks, exp_centered_ranks

__all__ = [
    "CEM",
    "ChainPopulation",
    "ES",
    "ExplicitPopulation",
    "GA",
    "GASS",
    "NSES",
    "NSRES",
    "NoveltyES",
    "OPTIMIZERS",
    "Optimizer",
    "Population",
    "centered_ranks",
    "exp_centered_ranks",
    "make_chain_member",
    "make_member",
    "make_noise",
    "make_optimizer",
]
