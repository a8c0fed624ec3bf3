"""Policy files: a policy network's flat float32 parameter vector with the shape it was trained for.

A file holds ``params`` (float32, docs/observations.md's layout: per layer the weight matrix out x in row-major, then the
bias), ``layers`` (sizes, input first), ``activation`` and ``obs_version`` (the observation layout the
input layer was trained on, docs/observations.md), and optionally ``metadata``: one JSON string saying how
it was trained (the mission's content hash, algorithm, settings, iterations, commit), so a policy used on
another mission than its own can be warned about. It is an ``.npz`` read with ``allow_pickle=False``, so
loading a file never runs code from it.
"""

from __future__ import annotations

import json
import numbers
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from swarm_evolve import _core, npz

OBS_VERSION = _core.OBS_VERSION
OBS_SIZE = _core.OBS_SIZE
N_OUTPUTS = _core.POLICY_OUTPUTS
DEFAULT_LAYERS = (OBS_SIZE, 200, 200, 50, N_OUTPUTS)
ACTIVATIONS = _core.ACTIVATIONS
FORMAT = "swarm-policy-1"
_KEYS = ("params", "layers", "activation", "obs_version")
_SMALL_BYTES = 1 << 16  # layers, activation, obs_version, metadata: a few values each
MAX_PARAMS = 2**31 - 1  # the engine counts parameters in an int
_TEXT_METADATA = ("mission", "mission_sha256")  # read as text by the other-mission warning (sim.py)


class PolicyError(ValueError):
    """A policy file or parameter vector is unreadable, malformed, or does not fit the mission."""


def n_params(layers) -> int:
    """Number of parameters of an MLP with these layer sizes (input first): sum of out*in + out."""
    layers = [int(n) for n in layers]
    return sum(o * i + o for i, o in zip(layers[:-1], layers[1:]))


def layer_string(layers) -> str:
    return "-".join(str(int(n)) for n in layers)


@dataclass(frozen=True)
class Policy:
    """A parameter vector and the network shape it belongs to. ``source`` names its file, if any."""

    params: np.ndarray
    layers: tuple[int, ...] = DEFAULT_LAYERS
    activation: str = "tanh"
    obs_version: int = OBS_VERSION
    source: str | None = field(default=None, compare=False)
    metadata: dict = field(default_factory=dict, compare=False)  # how it was trained; {} when unknown

    def __post_init__(self):
        where = f"policy file {self.source}" if self.source else "policy"
        if isinstance(self.layers, (str, bytes)) or not all(
                isinstance(n, numbers.Integral) and not isinstance(n, bool) for n in self.layers):
            raise PolicyError(f"{where}: layers must be integers, got {list(self.layers)[:8]}")
        layers = tuple(int(n) for n in self.layers)
        if len(layers) < 2 or min(layers) < 1:
            raise PolicyError(f"{where}: layers must be at least two positive sizes, got {list(self.layers)}")
        if self.activation not in ACTIVATIONS:
            raise PolicyError(f"{where}: unknown activation '{self.activation}' (one of {', '.join(ACTIVATIONS)})")
        params = np.ascontiguousarray(self.params, dtype=np.float32)
        if params.ndim != 1:
            raise PolicyError(f"{where}: params must be a flat vector, got shape {params.shape}")
        if params.size != n_params(layers):
            raise PolicyError(f"{where}: {params.size} parameters do not fit layers {layer_string(layers)} "
                              f"({n_params(layers)} parameters)")
        if not np.all(np.isfinite(params)):
            raise PolicyError(f"{where}: params contain NaN or infinite values")
        object.__setattr__(self, "layers", layers)
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "obs_version", int(self.obs_version))

    @property
    def n_params(self) -> int:
        return int(self.params.size)

    @property
    def shape(self) -> str:
        """The layer sizes as written in messages, e.g. '102-200-200-50-3'."""
        return layer_string(self.layers)

    def describe(self) -> str:
        return f"policy file {self.source}" if self.source else "policy"


def save(path: str | Path, params, layers=DEFAULT_LAYERS, activation: str = "tanh",
         obs_version: int = OBS_VERSION, metadata: dict | None = None) -> Path:
    """Writes a policy file exactly at `path` (no extension is added). `params` may also be a Policy.
    `metadata` (JSON-serializable) replaces a Policy's own."""
    if isinstance(params, Policy):
        policy = params
    else:
        policy = Policy(np.asarray(params), tuple(layers), activation, obs_version)
    meta = policy.metadata if metadata is None else metadata
    extra = {"metadata": np.str_(json.dumps(meta, sort_keys=True))} if meta else {}
    path = Path(path)
    with open(path, "wb") as f:  # a file object keeps numpy from appending ".npz" to the name
        np.savez(f, format=np.str_(FORMAT), params=policy.params, layers=np.asarray(policy.layers, dtype=np.int64),
                 activation=np.str_(policy.activation), obs_version=np.int64(policy.obs_version), **extra)
    return path


def load(path: str | Path, fits: tuple[tuple[int, ...], str] | None = None, needed_by: str = "the mission") -> Policy:
    """Reads a policy file; raises PolicyError naming the file if it is missing, damaged or incomplete.

    Every array's declared shape and type is checked before its data is read, so a header claiming
    10^12 parameters or a member that inflates to gigabytes costs nothing. With `fits` (the layers and
    activation the caller's mission runs), a file of another network is refused before its parameters are
    read: a small file whose header matches its own layers may still inflate to gigabytes of parameters
    no mission asked for."""
    path = Path(path)
    where = f"policy file {path}"
    problem = npz.file_problem(path)
    if problem:
        raise PolicyError(f"{where}: {problem}")
    try:
        declared, values = npz.read_checked(path, _KEYS, (*_KEYS[1:], "metadata"), _SMALL_BYTES)
        layers = _layers(values["layers"], where)
        if fits is not None and (layers != tuple(fits[0]) or str(values["activation"]) != fits[1]):
            raise PolicyError(f"{where} has layers {layer_string(layers)} {values['activation']!s} but {needed_by} "
                              f"needs {layer_string(fits[0])} {fits[1]}")
        shape, dtype = declared["params"]
        if dtype.kind != "f":
            raise PolicyError(f"{where}: params must be floating point, got {dtype}")
        if len(shape) != 1:
            raise PolicyError(f"{where}: params must be a flat vector, got shape {shape}")
        if shape[0] != n_params(layers):
            raise PolicyError(f"{where}: {shape[0]} parameters do not fit layers {layer_string(layers)} "
                              f"({n_params(layers)} parameters)")
        params = npz.read(path, ["params"])["params"]
    except npz.Missing as error:
        raise PolicyError(f"{where}: {error} (not a swarm policy file?)") from None
    except npz.NpzError as error:
        raise PolicyError(f"{where}: cannot read it as a policy (.npz) file: {error}") from None
    activation = values["activation"]
    if activation.ndim != 0 or activation.dtype.kind != "U":
        raise PolicyError(f"{where}: activation must be a single string, got {activation.dtype} of shape {activation.shape}")
    obs_version = values["obs_version"]
    if obs_version.ndim != 0 or obs_version.dtype.kind not in "iu":
        raise PolicyError(f"{where}: obs_version must be a single integer")
    return Policy(params, layers, str(activation.item()), int(obs_version.item()), source=str(path),
                  metadata=_metadata(values.get("metadata"), where))


def _metadata(array: np.ndarray | None, where: str) -> dict:
    if array is None:
        return {}
    try:
        meta = json.loads(str(array.item())) if array.ndim == 0 and array.dtype.kind == "U" else None
    except (ValueError, RecursionError):  # RecursionError: nested deeper than the decoder's stack
        meta = None
    if not isinstance(meta, dict):
        raise PolicyError(f"{where}: metadata must be one JSON object string")
    for key in _TEXT_METADATA:
        if key in meta and not isinstance(meta[key], str):
            raise PolicyError(f"{where}: metadata key '{key}' must be a string, got {type(meta[key]).__name__}")
    return meta


def _layers(array: np.ndarray, where: str) -> tuple[int, ...]:
    """Layer sizes as stored: integers only (a float size would be truncated, a string one guessed at)."""
    if array.ndim != 1 or array.dtype.kind not in "iu":
        raise PolicyError(f"{where}: layers must be a list of integers, got {array.dtype} of shape {array.shape}")
    layers = tuple(int(n) for n in array)
    if len(layers) < 2 or min(layers) < 1 or n_params(layers) > MAX_PARAMS:
        raise PolicyError(f"{where}: layers {list(layers)[:8]} must be at least two positive sizes with at most "
                          f"{MAX_PARAMS} parameters in all")
    return layers
