"""Type stubs for the compiled engine (private: use swarm_evolve.Simulator, swarm_evolve.Episode, swarm_evolve.registry, swarm_evolve.policy)."""

from typing import Any

import numpy as np
import numpy.typing as npt

OBS_SIZE: int
OBS_VERSION: int
EVENT_TYPES: tuple[str, ...]   # Event::type codes, in order
STAGE_NAMES: tuple[str, ...]   # the step's timed stages, in order
ACTIVATIONS: tuple[str, ...]   # Activation codes, in order
STAT_NAMES: tuple[str, ...]    # score, then TeamStats' counts, then its final position (x, y, z)
POSITION_STAT_NAMES: tuple[str, ...]  # the final position's statistics, floats as the score is
MAX_TEAMS: int                 # teams a mission may have (a bit each in the alliance masks)
POLICY_OUTPUTS: int            # outputs of every policy network (speed, heading, altitude commands)
PRECISIONS: tuple[str, ...]    # the policy precisions, fp32 first
DEFAULT_POLICY_NAME: str       # the policy a neural group that names none runs
DEFAULT_POLICY_HIDDEN: tuple[int, ...]  # that network's hidden layer widths (docs/observations.md, The network)
POSITION_LIMIT: float          # m from the origin, for every position
BUILD_ISA: str                 # the instruction set the engine was compiled for, e.g. avx512f+fma
BUILD_SANITIZED: bool          # built with the sanitizers (make sanitize)
# The run, team, entity and policy sections' fields (cpp/include/swarm/config.h): {section: [{name, kind,
# default, required, min, max, doc, choices, plugin_kind, in_file, sub}]}.
MISSION_SCHEMA: dict[str, list[dict[str, Any]]]

def plugin_registry() -> list[dict[str, Any]]:
    """Every plugin: {kind, name, doc, params: [{name, type, default, unit, min, max, doc, choices, required,
    tunable, scale}], pairs_with}."""

class Model:
    """A compiled mission: immutable, shared by every episode. Pickles as `config`, compiled again."""
    def __init__(self, config: dict[str, Any]) -> None:
        """Compiles MissionSpec.engine_config(); raises ValueError naming the bad part."""
    @property
    def config(self) -> dict[str, Any]:
        """The engine configuration it was compiled from."""
    @property
    def policies(self) -> list[dict[str, Any]]:
        """Per network: {name, layers, activation, n_params (of one copy), copies (1, or one per agent that
        runs it: the parameters are the copies' vectors end to end), precision (as run), kernel (run on this
        machine: fp32, avx512_bf16, amx_bf16, int8_scalar, int8_avx2, int8_avx_vnni or int8_avx512_vnni),
        teams, n_agents}."""
    @property
    def n_agent(self) -> int: ...
    @property
    def agent_team(self) -> list[int]: ...
    @property
    def agent_kind(self) -> list[str]: ...
    @property
    def team_names(self) -> list[str]: ...
    @property
    def obs_size(self) -> int: ...
    @property
    def dt(self) -> float: ...
    @property
    def max_steps(self) -> int: ...
    def initial_policy(self, name: str) -> npt.NDArray[np.float32]:
        """The network's LeCun-uniform initial parameters, seeded by the mission's run.seed."""
    def policy_forward(self, name: str, params: npt.NDArray[np.float32], obs: npt.NDArray[np.float32],
                       ) -> npt.NDArray[np.float32]:
        """The named network's outputs (n_out, n) for observations (n_in, n), by the policy stage's kernel."""

class Data:
    """One episode's state: reset per seed, stepped in two phases. Views are zero-copy, rows are agents.
    Pickles (and deep-copies) as its Model, its gains and the bytes of its whole state: the copy continues
    the episode to the same bits; ValueError when the bytes do not fit the Model."""
    def __init__(self, model: Model) -> None: ...
    def set_policy(self, name: str, params: npt.NDArray[np.float32]) -> None: ...
    def reset_policies(self) -> None:
        """Every network back to its seeded initial parameters."""
    def set_gains(self, gains: list[tuple[int, str, str, float]]) -> None:
        """This episode's tunable plugin parameters, [(entity, slot, parameter, value)]: those plugins are
        rebuilt with the values for this Data alone (the Model is unchanged); [] runs the Model's again.
        ValueError naming entities[k].slot.parameter for a value that is not tunable or out of bounds."""
    def reset(self, seed: int) -> None: ...
    def step_observe(self) -> None:
        """Sense, observations, policy forward (allowed on an ended episode: its final state)."""
    def step_advance(self) -> None:
        """Autonomy through the end conditions; ValueError once the episode has ended."""
    def score(self) -> dict[str, dict[str, float]]:
        """The metric evaluated now: {team: statistics}."""
    def run(self, seed: int, record: bool = False, profile: bool = False) -> dict[str, Any]:
        """A whole episode with the GIL released: {steps, sim_time, teams, replay?, stage_seconds?}."""
    time: float
    steps: int
    done: bool
    events: list[tuple[int, float, int, int, int, bool]]
    pos: npt.NDArray[np.float64]         # (n, 3) read-only
    vel: npt.NDArray[np.float64]         # (n, 3) read-only
    att: npt.NDArray[np.float64]         # (n, 3) read-only
    alive: npt.NDArray[np.bool_]         # (n,) read-only
    team: npt.NDArray[np.int32]          # (n,) read-only
    obs: npt.NDArray[np.float32]         # (n, obs_size) read-only
    policy_out: npt.NDArray[np.float32]  # (n, 3) read-only
    action: npt.NDArray[np.float64]      # (n, 3) writeable: the `external` autonomy's command buffer
    commands: dict[str, npt.NDArray[Any]]

class Rollout:
    """Many episodes of one model in lockstep, batched per network."""
    def __init__(self, model: Model) -> None: ...
    def run(self, seeds: list[int], members: list[dict[str, npt.NDArray[np.float32]]], record: bool = False,
            gains: list[list[tuple[int, str, str, float]]] = ...) -> list[dict[str, Any]]:
        """Episode b plays members[b] on seeds[b], with gains[b] as Data.set_gains takes them (none when
        gains is empty), with the GIL released; results in order."""

class Lockstep:
    """One step's two phases over many episodes of one Model in one call, with the GIL released (the env's
    vector form). The episodes must run the same parameters for each network."""
    def __init__(self, model: Model) -> None: ...
    def observe(self, datas: list[Data]) -> None:
        """Every episode's sense stage, then each network once per layer over all their live agents."""
    def advance(self, datas: list[Data]) -> None:
        """The rest of the step for the episodes that have not ended."""

class _testing:
    """Test and benchmark hooks into engine internals (not API)."""
    @staticmethod
    def lane_function(name: str, a: npt.NDArray[np.float64], b: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    @staticmethod
    def k_nearest(pos: npt.NDArray[np.float64], team: npt.NDArray[np.int32], k: int = ..., sensor_range: float = ...,
                  packed: bool = ...) -> tuple[npt.NDArray[np.int32], npt.NDArray[np.int32]]: ...
    @staticmethod
    def time_policy_forward(model: Model, name: str, params: npt.NDArray[np.float32], n: int, repeats: int) -> float: ...
    @staticmethod
    def mission_config(config: dict[str, Any]) -> dict[str, Any]:
        """{run, teams, groups, policies}: the tabled values the engine fills from an engine_config() dict."""
    @staticmethod
    def dense_tanh(x: npt.NDArray[np.float32]) -> npt.NDArray[np.float32]: ...
    @staticmethod
    def int8_kernels() -> list[str]:
        """The int8 kernels this CPU runs, int8_scalar first; an int8 policy gets the last unless one is forced."""
    @staticmethod
    def set_int8_kernel(kernel: str) -> None:
        """Forces the int8 kernel of models compiled afterwards ('auto': the detected one)."""
