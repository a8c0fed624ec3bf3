"""Reading `.npz` archives whose sizes are checked before any data is read.

`np.load` trusts the file: a header claiming 10^12 floats allocates them (MemoryError), and a small
member that inflates to gigabytes is inflated whole before its size can be checked. Here each member's
`.npy` header (shape and dtype, a few bytes at its start) is read first, the caller checks those, and only
then is the data read, at most the bytes the header declares. Object arrays are refused: reading them
would unpickle.
"""

from __future__ import annotations

import math
import zipfile
import zlib
from pathlib import Path

import numpy as np

Header = tuple[tuple[int, ...], np.dtype]
_ERRORS = (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error, NotImplementedError)
_NPY_MAGIC = b"\x93NUMPY"


class NpzError(ValueError):
    """The file is not a readable archive of plain arrays; the message says why, without the file name."""


def nbytes(header: Header) -> int:
    shape, dtype = header
    return math.prod(shape) * dtype.itemsize


def headers(path: str | Path) -> dict[str, Header]:
    """{key: (shape, dtype)} of every array in the archive, read without reading the data."""
    try:
        with zipfile.ZipFile(path) as archive:
            return {info.filename[:-4]: _header(archive, info) for info in archive.infolist()
                    if info.filename.endswith(".npy")}
    except NpzError:
        raise
    except _ERRORS as error:
        with open(path, "rb") as f:
            if f.read(len(_NPY_MAGIC)) == _NPY_MAGIC:
                raise NpzError("a single array (.npy), not an .npz archive of named arrays") from None
        raise NpzError(f"not an .npz archive ({error})") from None


def _header(archive: zipfile.ZipFile, info: zipfile.ZipInfo) -> Header:
    with archive.open(info) as f:
        shape, _, dtype = _read_header(f, info.filename[:-4])
    return shape, dtype


def _read_header(f, key: str) -> tuple[tuple[int, ...], bool, np.dtype]:
    try:
        version = np.lib.format.read_magic(f)
        read = np.lib.format.read_array_header_1_0 if version == (1, 0) else np.lib.format.read_array_header_2_0
        shape, fortran, dtype = read(f)
    except _ERRORS as error:
        raise NpzError(f"key '{key}' has no valid array header ({error})") from None
    if dtype.hasobject:
        raise NpzError(f"key '{key}' holds Python objects; expected plain numbers or text")
    return tuple(int(n) for n in shape), bool(fortran), dtype


def read(path: str | Path, keys) -> dict[str, np.ndarray]:
    """Reads `keys` (whose headers the caller has checked); each member yields at most its declared bytes."""
    out = {}
    try:
        with zipfile.ZipFile(path) as archive:
            for key in keys:
                with archive.open(f"{key}.npy") as f:
                    shape, fortran, dtype = _read_header(f, key)
                    size = nbytes((shape, dtype))
                    data = f.read(size)
                    if len(data) != size:
                        raise NpzError(f"key '{key}' is cut short: {len(data)} of {size} bytes")
                    array = np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C")
                    out[key] = array.copy()  # writable, and no longer tied to the bytes read
    except NpzError:
        raise
    except _ERRORS as error:
        raise NpzError(f"the archive is damaged ({error})") from None
    return out

