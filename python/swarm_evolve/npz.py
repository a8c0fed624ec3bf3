"""Reading `.npz` archives whose sizes are checked before any data is read.

`np.load` trusts the file: a header claiming 10^12 floats allocates them (MemoryError), and a small
member that inflates to gigabytes is inflated whole before its size can be checked. Here each member's
`.npy` header (shape and dtype, a few bytes at its start) is read first, the caller checks those, and only
then is the data read, at most the bytes the header declares. Object arrays are refused: reading them
would unpickle. A member whose zip entry is smaller, uncompressed, than its header declares is cut short,
and is refused before it is inflated.

`read_checked` is the order every reader of these files (policy, member and replay files) follows: the
headers, the required keys, the small arrays' sizes, the small arrays; the caller checks the large arrays'
declared shapes against those and only then reads them with `read`.
"""

from __future__ import annotations

import lzma
import math
import os
import stat
import zipfile
import zlib
from collections.abc import Iterable
from pathlib import Path

import numpy as np

Header = tuple[tuple[int, ...], np.dtype]
# RuntimeError: an encrypted member (zipfile wants a password); LZMAError: a damaged LZMA stream (bz2's
# damage is an OSError); NotImplementedError: a compression method zipfile lacks.
_ERRORS = (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error, lzma.LZMAError, RuntimeError,
           NotImplementedError)
_NPY_MAGIC = b"\x93NUMPY"


class NpzError(ValueError):
    """The file is not a readable archive of plain arrays; the message says why, without the file name."""


class Missing(NpzError):
    """Required keys are absent; `keys` names them in the order asked for."""

    def __init__(self, keys: list[str]):
        super().__init__(f"missing {', '.join(keys)}")
        self.keys = keys


def nbytes(header: Header) -> int:
    shape, dtype = header
    return math.prod(shape) * dtype.itemsize


def file_problem(path: str | Path) -> str | None:
    """Why `path` cannot be read as an archive before anything opens it, or None: missing, a name the
    system refuses, or no regular file (a pipe or a device would block the zip reader, or never end)."""
    try:
        mode = os.stat(path).st_mode
    except FileNotFoundError:
        return "no such file"
    except OSError as error:
        return error.strerror or str(error)
    return None if stat.S_ISREG(mode) else "not a regular file (a folder, pipe or device)"


def headers(path: str | Path) -> dict[str, Header]:
    """{key: (shape, dtype)} of every array in the archive, read without reading the data."""
    problem = file_problem(path)
    if problem:
        raise NpzError(problem)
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
    key = info.filename[:-4]
    with archive.open(info) as f:
        shape, _, dtype = _read_header(f, key)
        declared = f.tell() + nbytes((shape, dtype))
    if info.file_size < declared:  # the zip entry's own size, from its directory: nothing inflated yet
        raise NpzError(f"key '{key}' is cut short: its entry holds {info.file_size} bytes, its header declares "
                       f"{declared}")
    return shape, dtype


def read_checked(path: str | Path, required: Iterable[str], small: Iterable[str],
                 small_bytes: int) -> tuple[dict[str, Header], dict[str, np.ndarray]]:
    """(declared headers, small arrays): every key of `required` present (else Missing), and each key of
    `small` that is present declaring at most `small_bytes` before it is read (else NpzError naming it)."""
    declared = headers(path)
    missing = [key for key in required if key not in declared]
    if missing:
        raise Missing(missing)
    present = [key for key in small if key in declared]
    for key in present:
        if nbytes(declared[key]) > small_bytes:
            raise NpzError(f"'{key}' declares {nbytes(declared[key])} bytes; expected a few values")
    return declared, read(path, present)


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

