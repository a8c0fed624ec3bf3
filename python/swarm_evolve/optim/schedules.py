"""Hyperparameters that may be a constant or a function of the iteration counter k (k = 0, 1, ...).

A schedule's value is a pure function of the stored iteration counter, never of wall time or of how
many times it was called, so a run resumed from a checkpoint sees exactly the values it would have.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from numbers import Real


class Schedule:
    """Wraps a float or a callable k -> float, checking every value against the allowed range.

    ``minimum_inclusive`` allows the lower bound 0 itself (e.g. an extra noise term that decays to 0);
    ``maximum`` is an inclusive upper bound (e.g. a smoothing factor in (0, 1]).
    """

    def __init__(
        self,
        name: str,
        value: float | Callable[[int], float],
        *,
        minimum_inclusive: bool = False,
        maximum: float | None = None,
    ) -> None:
        self.name = name
        self._minimum_inclusive = minimum_inclusive
        self._maximum = maximum
        if callable(value):
            self._fn = value
            self.constant = None
        else:
            self.constant = self._check(value, None)
            self._fn = None
        # Fail at construction, not mid-run, if the schedule is wrong from the start.
        self(0)

    def _expected(self) -> str:
        low = ">= 0" if self._minimum_inclusive else "> 0"
        high = f" and <= {self._maximum}" if self._maximum is not None else ""
        return f"a finite number {low}{high}"

    def _check(self, value: object, k: int | None) -> float:
        where = "" if k is None else f" (schedule value at iteration {k})"
        if isinstance(value, bool) or not isinstance(value, Real):
            raise ValueError(f"{self.name} must be {self._expected()} or a callable k -> float, got {value!r}{where}")
        v = float(value)
        too_low = v < 0 if self._minimum_inclusive else v <= 0
        too_high = self._maximum is not None and v > self._maximum
        if not math.isfinite(v) or too_low or too_high:
            raise ValueError(f"{self.name} must be {self._expected()}, got {v!r}{where}")
        return v

    def __call__(self, k: int) -> float:
        if self._fn is None:
            return self.constant
        return self._check(self._fn(int(k)), int(k))
