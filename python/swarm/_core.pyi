"""Type stubs for the compiled engine (private: use swarm.Simulator, swarm.registry, swarm.policy)."""

from typing import Any

import numpy as np
import numpy.typing as npt

OBS_SIZE: int
OBS_VERSION: int
EVENT_TYPES: tuple[str, ...]

def plugin_registry() -> list[dict[str, Any]]:
    """Every plugin: {kind, name, doc, params: [{name, type, default, unit, min, max, doc, choices, required}],
    pairs_with}."""

def k_nearest(pos: npt.NDArray[np.float64], team: npt.NDArray[np.int32], k: int = ..., sensor_range: float = ...,
              ) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.int32]]:
    """Test hook for the spatial index: (allies (n, k), enemies (n, k)) rows, -1 where missing."""

class Engine:
    def __init__(self, config: dict[str, Any]) -> None:
        """Compiles MissionSpec.engine_config(); raises ValueError naming the bad part."""
    def run(self, seed: int, record: bool = False, policies: dict[str, npt.NDArray[np.float32]] = ...,
            profile: bool = False) -> dict[str, Any]:
        """One episode with the GIL released: {steps, sim_time, teams: {name: stats}, replay?, stage_seconds?}."""
    def observe(self, seed: int) -> npt.NDArray[np.float32]:
        """The (102, n) observations right after reset(seed)."""
    def policy_forward(self, name: str, params: npt.NDArray[np.float32], obs: npt.NDArray[np.float32],
                       ) -> npt.NDArray[np.float32]:
        """The named network's outputs (n_out, n) for observations (n_in, n)."""
    def time_policy_forward(self, name: str, params: npt.NDArray[np.float32], n: int, repeats: int) -> float:
        """Seconds for `repeats` bare forward passes of the named network over `n` agents."""
    def initial_policy(self, name: str) -> npt.NDArray[np.float32]:
        """The network's LeCun-uniform initial parameters, seeded by the mission's run.seed."""
    @property
    def policies(self) -> list[dict[str, Any]]: ...
    @property
    def n_agent(self) -> int: ...
    @property
    def agent_team(self) -> list[int]: ...
    @property
    def agent_kind(self) -> list[str]: ...
