"""`ChainCache`: a worker's decoded GA genomes, so a child costs about one noise draw instead of its whole chain.

A Deep GA genome is its chain of mutation seeds (optim/ga.py, Such et al. 2017 Sec. 3), and decoding it
from θ_0 costs one noise draw per generation of its age: 130-155 ms of CPU a member at generation 150 of the
71,003-parameter network (1.3 ms a draw on an AMD EPYC Zen 3 core), several times its episode. A child is
its parent's chain plus one seed, and its parent was a member of the previous generation, decoded by one
of the W workers. So each worker keeps the genomes it decoded, keyed by chain, and decodes a member from
its longest cached prefix (make_chain_member from that ancestor): the same additions in the same order,
so the same bits as decoding from θ_0 (tests/evaluate/test_chain_cache.py). A worker holds a given parent
about one time in W; when it does not, it decodes the parent from an older ancestor and keeps it, so the
parent's other children cost one draw each. benchmarks/ga_decode.py measures it at generation 150, N 300,
71,003 parameters: 1.1 draws a member on 2 workers, 2.2 on 8, against 144 from θ_0.

The cache holds at most BUDGET_BYTES of vectors per side, least recently used first out, and is emptied
when the side's published centre or σ changes (another run on the same pool).
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np

from swarm_evolve.optim import make_chain_member

# 470 genomes of the 71k-parameter network (570 KB each): at N = 300 a worker of W decodes 300 / W of them
# and some of their parents a generation, so this spans several of its generations.
BUDGET_BYTES = 256 * 2**20


class ChainCache:
    """Decoded genomes of one side's GA distribution (centre θ_0, σ), keyed by their seed chains."""

    def __init__(self, budget_bytes: int = BUDGET_BYTES):
        self.budget_bytes = int(budget_bytes)
        self._vectors: OrderedDict[tuple[int, ...], np.ndarray] = OrderedDict()
        self._centre: np.ndarray | None = None
        self._sigma: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self._vectors)

    def member(self, centre: np.ndarray, sigma: np.ndarray, chain: tuple[int, ...]) -> np.ndarray:
        """θ_0 + Σ_j σ ⊙ ε(chain_j), read-only, with the bits of make_chain_member(centre, sigma, chain)."""
        self._follow(centre, sigma)
        chain = tuple(chain)
        known = next((k for k in range(len(chain), 0, -1) if chain[:k] in self._vectors), 0)
        if known == len(chain) and known:
            self._vectors.move_to_end(chain)
            return self._vectors[chain]
        if known:
            self._vectors.move_to_end(chain[:known])  # an ancestor in use stays: its other descendants need it
        start = self._vectors[chain[:known]] if known else centre
        if known < len(chain) - 1:
            # The parent is kept too: its other children (about N / T of them) then cost one draw each.
            start = self._decode(start, sigma, chain[:-1], known)
            known = len(chain) - 1
        return self._decode(start, sigma, chain, known)

    def _follow(self, centre: np.ndarray, sigma: np.ndarray) -> None:
        """Empties the cache when the distribution is not the one its genomes were decoded against."""
        if centre is self._centre and sigma is self._sigma:
            return
        same = (self._centre is not None and np.array_equal(centre, self._centre)
                and np.array_equal(sigma, self._sigma))
        if not same:
            self._vectors.clear()
        # Each publication copies the distribution afresh; holding the new arrays keeps the check above to
        # an identity test for the rest of the iteration.
        self._centre, self._sigma = centre, sigma

    def _decode(self, start: np.ndarray, sigma: np.ndarray, chain: tuple[int, ...], known: int) -> np.ndarray:
        """`chain`'s genome from `start`, the decoded genome of its first `known` seeds; kept, read-only."""
        theta = make_chain_member(start, sigma, chain[known:])
        theta.flags.writeable = False
        if not chain:
            return theta  # θ_0 itself is the centre; nothing to save
        self._vectors[chain] = theta
        most = max(1, self.budget_bytes // max(theta.nbytes, 1))
        while len(self._vectors) > most:
            self._vectors.popitem(last=False)
        return theta
