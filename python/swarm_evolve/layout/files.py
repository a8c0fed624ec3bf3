"""Member files: a whole layout (several networks plus gains, each named) in one file, for runs whose member
is more than one policy network; `swarm-run --policy FILE` and `swarm-evolve --init FILE` load them (a
single network is saved as a policy file).

A file holds the member `vector` (float64, as trained), its blocks' `blocks` names and `sizes`,
`obs_version` (what its networks' input layers were trained on) and, for reading, the gains' `gains`
names and decoded `gain_values`. Loading checks the blocks against the mission's layout by name and size,
so a file that does not fit is refused with both layouts named.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from swarm_evolve import npz
from swarm_evolve.layout.blocks import GainBlock
from swarm_evolve.layout.layout import Layout
from swarm_evolve.policy import OBS_VERSION, PolicyError

FORMAT = "swarm-member-1"
_SMALL = ("format", "blocks", "sizes", "obs_version")
_SMALL_BYTES = 1 << 20  # names and sizes of a few blocks


def save_member(path: str | Path, layout: Layout, vector) -> Path:
    path = Path(path)
    vector = np.asarray(vector, dtype=np.float64)
    gains = [g for b in layout.blocks if isinstance(b, GainBlock) for g in b.gains]
    values = layout.gain_values(vector)
    with open(path, "wb") as f:  # a file object keeps numpy from appending ".npz" to the name
        np.savez(f, format=np.str_(FORMAT), vector=vector, blocks=np.array(layout.names, dtype=np.str_),
                 sizes=np.array([b.size for b in layout.blocks], dtype=np.int64), obs_version=np.int64(OBS_VERSION),
                 gains=np.array([g.name for g in gains], dtype=np.str_),
                 gain_values=np.array([values[g.targets[0]] for g in gains], dtype=np.float64))
    return path


def is_member_file(path: str | Path) -> bool:
    """True when `path` is an .npz whose `format` says member file (a policy file's says policy)."""
    try:
        _, small = npz.read_checked(path, ("format",), ("format",), _SMALL_BYTES)
        return str(small["format"]) == FORMAT
    except (npz.NpzError, OSError):
        return False


def load_member(path: str | Path, layout: Layout) -> np.ndarray:
    """The member vector of a file that fits `layout`; PolicyError naming the file and both layouts if not."""
    path = Path(path)
    where = f"member file {path}"
    problem = npz.file_problem(path)
    if problem:
        raise PolicyError(f"{where}: {problem}")
    try:
        declared, small = npz.read_checked(path, _SMALL + ("vector",), _SMALL, _SMALL_BYTES)
        if small["format"].ndim != 0 or str(small["format"]) != FORMAT:
            raise PolicyError(f"{where}: format {small['format']!s} is not {FORMAT}")
        names, sizes = small["blocks"], small["sizes"]
        if names.ndim != 1 or names.dtype.kind != "U" or sizes.shape != names.shape or sizes.dtype.kind not in "iu":
            raise PolicyError(f"{where}: blocks and sizes must be equal-length lists of names and integers")
        held = " + ".join(f"{n}[{int(s)}]" for n, s in zip(names, sizes)) or "(empty)"
        if list(names) != list(layout.names) or [int(s) for s in sizes] != [b.size for b in layout.blocks]:
            raise PolicyError(f"{where} holds layout {held}, but mission {layout.mission.name} trains layout "
                              f"{layout.describe()}")
        if small["obs_version"].ndim != 0 or int(small["obs_version"]) != OBS_VERSION:
            raise PolicyError(f"{where}: was trained on observation version {small['obs_version']!s} but the "
                              f"engine computes version {OBS_VERSION}")
        shape, dtype = declared["vector"]
        if dtype.kind != "f" or shape != (layout.size,):
            raise PolicyError(f"{where}: vector has shape {shape} dtype {dtype}; layout {held} needs "
                              f"({layout.size},) floats")
        vector = npz.read(path, ["vector"])["vector"].astype(np.float64)
    except npz.Missing as error:
        raise PolicyError(f"{where}: {error} (not a swarm member file?)") from None
    except npz.NpzError as error:
        raise PolicyError(f"{where}: cannot read it as a member (.npz) file: {error}") from None
    if not np.all(np.isfinite(vector)):
        raise PolicyError(f"{where}: the vector holds NaN or inf")
    return vector
