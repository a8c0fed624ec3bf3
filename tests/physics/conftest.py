"""Fixtures for the physics tests (helpers in physics_helpers.py)."""

from __future__ import annotations

import pytest

from tests.physics.physics_helpers import fly


@pytest.fixture
def fixed_wing():
    """fixed_wing(*overrides, seed=None) -> Flight of missions/fixed_wing.yaml (1 aircraft, 200 m, east, 25 m/s)."""
    return lambda *o, seed=None: fly("fixed_wing.yaml", *o, seed=seed)


@pytest.fixture
def quadrotor():
    """quadrotor(*overrides, seed=None) -> Flight of missions/quadrotor.yaml (1 quadcopter at rest, 100 m)."""
    return lambda *o, seed=None: fly("quadrotor.yaml", *o, seed=seed)
