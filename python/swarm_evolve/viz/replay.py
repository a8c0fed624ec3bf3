"""Reading and checking replay files (the format of swarm_evolve.replay_format, see docs/replay.md).

The engine writes the replay; this module checks a file against the format, so the renderers can trust a
loaded replay and every mistake is reported once, with the file, the key and what was expected.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from swarm_evolve import npz
from swarm_evolve.replay_format import (  # noqa: F401 (FORMAT_VERSION: this module's readers import it from here)
    COLLISION_KINDS, FILE_DTYPES, FORMAT_VERSION, INDEX_RANGES, OPTIONAL, SCHEMA, TOGETHER,
)
from swarm_evolve.viz.errors import ReplayError

# dtype class -> the dtype a loaded replay holds. Floats and integers of other widths than the file's are
# accepted and converted, so a hand-made replay (float32 positions, int64 indices) still loads.
_LOADED = {"float": np.float64, "int": np.int64, "bool": np.bool_, "str": np.str_, "uint8": np.uint8}
_SCALARS = {"mission": str, "dt": float, "format_version": int}
# Keys that must hold finite numbers: the drawing scales its axes to them (a NaN base failed in nice_ticks).
_PER_AGENT_STEP = ("pos", "vel", "att")
_FINITE = ("pos", "vel", "att", "team_base", "team_base_radius", "shot_t", "kill_t", "collision_t", "base_hit_t")
MAX_BYTES = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2


def load_replay(path: str | Path) -> dict[str, Any]:
    """Read and validate a replay .npz; raise ReplayError naming the file for any problem.

    The arrays' declared shapes are checked against each other and their total size against memory before
    any data is read, so a header claiming 10^12 floats or a member that inflates to gigabytes costs nothing."""
    path = Path(path)
    problem = npz.file_problem(path)
    if problem:
        raise ReplayError(f"{path}: {'no such replay file' if problem == 'no such file' else problem}")
    try:
        declared, _ = npz.read_checked(path, SCHEMA, (), 0)
        dims: dict[str, tuple[int, str]] = {}
        for key, (_, shape) in SCHEMA.items():
            _check_shape(_Declared(declared[key][0]), key, shape, dims, str(path))
        size = sum(npz.nbytes(declared[key]) for key in SCHEMA)
        if size > MAX_BYTES:
            raise ReplayError(f"{path}: its arrays declare {size / 2**30:.1f} GiB; expected at most "
                              f"{MAX_BYTES / 2**30:.1f} GiB (half this machine's memory)")
        data = npz.read(path, [*SCHEMA, *_present_optional(declared)])
    except npz.Missing as error:
        raise ReplayError(f"{path}: missing key(s) {', '.join(repr(k) for k in error.keys)}") from None
    except npz.NpzError as error:
        raise ReplayError(f"{path}: not a readable replay (.npz archive): {error}") from None
    return validate_replay(data, source=str(path))


def _present_optional(keys) -> list[str]:
    """The optional keys of `keys` to read: each one there, except a member of a TOGETHER set without the rest."""
    partial = {key for keys_ in TOGETHER if not all(k in keys for k in keys_) for key in keys_}
    return [key for key in OPTIONAL if key in keys and key not in partial]


class _Declared:
    """The shape an array's header declares, for _check_shape before the data is read."""

    def __init__(self, shape: tuple[int, ...]):
        self.shape = shape
        self.ndim = len(shape)


def validate_replay(data: Mapping[str, Any], source: str = "<replay>") -> dict[str, Any]:
    """Check a replay mapping against SCHEMA and return a normalized copy.

    Arrays come back with the dtypes of _LOADED; `mission`, `dt` and `format_version` come back as Python
    scalars. Keys outside the schema are ignored, so newer writers can add data without breaking readers.
    """
    missing = [key for key in SCHEMA if key not in data]
    if missing:
        raise ReplayError(f"{source}: missing key(s) {', '.join(repr(k) for k in missing)}")
    dims: dict[str, tuple[int, str]] = {}  # name -> (size, key that fixed it)
    out: dict[str, Any] = {}
    for key, (dtype_class, shape) in SCHEMA.items():
        array = _check_dtype(np.asarray(data[key]), key, dtype_class, source)
        _check_shape(array, key, shape, dims, source)
        out[key] = _SCALARS[key](array.item()) if key in _SCALARS else array
    _check_sizes(dims, source)
    for key in _present_optional(data):
        dtype_class, shape = OPTIONAL[key]
        out[key] = _check_dtype(np.asarray(data[key]), key, dtype_class, source)
        _check_shape(out[key], key, shape, dims, source)
    if "group" in out:
        unknown = sorted(set(out["group"].tolist()) - set(out["group_names"].tolist()))
        if unknown:
            raise ReplayError(f"{source}: key 'group' names group(s) {unknown} that are not in 'group_names'")
    _check_values(out, {name: size for name, (size, _) in dims.items()}, source)
    return out


def _check_dtype(array: np.ndarray, key: str, dtype_class: str, source: str) -> np.ndarray:
    target, name = _LOADED[dtype_class], FILE_DTYPES[dtype_class][1]
    kind = array.dtype.kind
    accepted = {
        "float": kind == "f",
        "int": kind in "iu",
        "bool": kind == "b",
        "str": kind == "U",
        "uint8": array.dtype == np.uint8,
    }[dtype_class]
    # An empty event array says nothing by its dtype (np.array([]) is float64), so any dtype is fine for it.
    if not accepted and array.size > 0:
        raise ReplayError(f"{source}: key '{key}' has dtype {array.dtype}, expected {name}")
    return array.astype(target, copy=False)


def _check_shape(array, key, shape, dims, source) -> None:
    expected = []
    for axis, dim in enumerate(shape):
        if isinstance(dim, int):
            expected.append(dim)
        elif dim in dims:
            expected.append(dims[dim][0])
        elif axis < array.ndim:
            dims[dim] = (array.shape[axis], key)
            expected.append(array.shape[axis])
        else:
            expected.append(dim)
    if array.shape != tuple(expected):
        names = ", ".join(str(d) for d in shape) + ("," if len(shape) == 1 else "")
        bound = [f"{d}={dims[d][0]} from '{dims[d][1]}'" for d in shape if isinstance(d, str) and d in dims
                 and dims[d][1] != key]
        where = f" where {', '.join(bound)}" if bound else ""
        raise ReplayError(f"{source}: key '{key}' has shape {array.shape}, expected ({names}){where}")


def _check_sizes(dims: dict[str, tuple[int, str]], source: str) -> None:
    if dims["T"][0] < 1:
        raise ReplayError(f"{source}: key 't' is empty, expected at least one time step (T >= 1)")
    if dims["N"][0] < 1 or dims["M"][0] < 1:
        raise ReplayError(f"{source}: keys 'team' and 'team_names' must name at least one agent and one team")


def _check_values(out: dict[str, Any], dims: dict[str, int], source: str) -> None:
    if out["format_version"] != FORMAT_VERSION:
        raise ReplayError(f"{source}: key 'format_version' is {out['format_version']}, "
                          f"expected {FORMAT_VERSION} (the only version this reader knows)")
    if not (np.isfinite(out["dt"]) and out["dt"] > 0):
        raise ReplayError(f"{source}: key 'dt' is {out['dt']}, expected a positive number of seconds")
    for key in (*_FINITE, *(["score"] if "score" in out else [])):
        values = out[key]
        if key in _PER_AGENT_STEP:  # a removed agent is not drawn, so its state may be anything
            values = values[out["alive"]]
        if not np.all(np.isfinite(values)):
            where = " where 'alive' is true" if key in _PER_AGENT_STEP else ""
            raise ReplayError(f"{source}: key '{key}' holds NaN or infinite values{where}, expected finite numbers")
    t = out["t"]
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0):
        raise ReplayError(f"{source}: key 't' must be finite and non-decreasing")
    names = out["team_names"].tolist()
    if len(set(names)) != len(names):
        raise ReplayError(f"{source}: key 'team_names' has duplicate names {names}")
    unknown = sorted(set(out["team"].tolist()) - set(names))
    if unknown:
        raise ReplayError(f"{source}: key 'team' names team(s) {unknown} that are not in 'team_names' {names}")
    for key, (low, dim) in INDEX_RANGES.items():
        values = out[key]
        if values.size and (values.min() < low or values.max() >= dims[dim]):
            raise ReplayError(f"{source}: key '{key}' has values in [{values.min()}, {values.max()}], "
                              f"expected indices in [{low}, {dims[dim] - 1}] ({dim}={dims[dim]})")
    bad_kinds = sorted(set(out["collision_kind"].tolist()) - set(COLLISION_KINDS))
    if bad_kinds:
        raise ReplayError(f"{source}: key 'collision_kind' has {bad_kinds}, "
                          f"expected one of {list(COLLISION_KINDS)}")
