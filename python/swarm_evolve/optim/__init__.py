"""Black-box optimizers of a flat parameter vector (fitness maximized), with one ask/tell interface.

ES (Fan et al. 2018 Alg. 2), CEM, GASS (Alg. 1) and, when pycma is installed, sep-CMA-ES. Members are
θ_i = μ + σ ⊙ (s_i ε_i) with ε_i regenerated from an integer seed, so workers receive seeds, not vectors.
"""

from .base import Optimizer
from .cem import CEM
from .es import ES
from .gass import GASS
from .population import ExplicitPopulation, Population, make_member, make_noise
from .registry import OPTIMIZERS, make_optimizer
from .shaping import centered_ranks, exp_centered_ranks

__all__ = [
    "CEM",
    "ES",
    "ExplicitPopulation",
    "GASS",
    "OPTIMIZERS",
    "Optimizer",
    "Population",
    "centered_ranks",
    "exp_centered_ranks",
    "make_member",
    "make_noise",
    "make_optimizer",
]
