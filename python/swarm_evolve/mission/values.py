"""Converting one raw mission value to its schema type.

YAML values must already have the right type; XML text (``XmlText``) is parsed. Each converter
returns the typed value or raises ``Invalid`` with what was expected.
"""

from __future__ import annotations

import math
import re

from swarm_evolve.mission.source import XmlText

# XML numbers in ASCII digits only: float() and int() also take other scripts' digits ("١٠") and
# underscores ("1_0"), which no mission means. Words like "inf" pass here and fail the finite check.
_FLOAT_TEXT = re.compile(r"[-+]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?|inf|infinity|nan)", re.I)
_INT_TEXT = re.compile(r"[-+]?[0-9]{1,4000}")  # within int()'s 4300-digit limit
_SHOWN = 40  # characters of a bad value quoted in a message

_TRUE = {"true", "yes", "on", "1"}
_FALSE = {"false", "no", "off", "0"}


class Invalid(Exception):
    def __init__(self, expected: str, problem: str = "wrong type"):
        super().__init__(expected)
        self.expected = expected
        self.problem = problem


def _describe(raw) -> str:
    text = f"'{printable(raw)}'" if isinstance(raw, XmlText) else f"{type(raw).__name__} {raw!r}"
    return text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."


def printable(text: str) -> str:
    """`text` with lone surrogates (which no file or terminal can encode) written as \\udXXX escapes."""
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


def _words(raw: XmlText) -> list[str]:
    return [w for w in re.split(r"[\s,]+", raw.strip()) if w]


def to_float(raw, expected: str = "a number") -> float:
    if isinstance(raw, XmlText):
        if not _FLOAT_TEXT.fullmatch(raw.strip()):
            raise Invalid(f"{expected}, got {_describe(raw)}")
        value = float(raw)
    elif isinstance(raw, (int, float)) and not isinstance(raw, bool):
        try:
            value = float(raw)
        except OverflowError:  # a YAML integer of hundreds of digits
            raise Invalid(f"a finite number, got {_describe(raw)}", "not finite") from None
    else:
        raise Invalid(f"{expected}, got {_describe(raw)}")
    if not math.isfinite(value):
        raise Invalid(f"a finite number, got {_describe(raw)}", "not finite")
    return value


def to_int(raw, expected: str = "an integer") -> int:
    if isinstance(raw, XmlText):
        if not _INT_TEXT.fullmatch(raw.strip()):
            raise Invalid(f"{expected}, got {_describe(raw)}")
        return int(raw.strip())
    if isinstance(raw, int) and not isinstance(raw, bool):
        return raw
    raise Invalid(f"{expected}, got {_describe(raw)}")


def to_bool(raw) -> bool:
    if isinstance(raw, XmlText):
        word = raw.strip().lower()
        if word in _TRUE:
            return True
        if word in _FALSE:
            return False
    elif isinstance(raw, bool):
        return raw
    raise Invalid(f"true or false, got {_describe(raw)}")


def to_str(raw) -> str:
    if isinstance(raw, str) and raw.strip():
        if printable(raw) != raw:  # a lone surrogate: a YAML "\\ud800" escape, or an -O argument's stray byte
            raise Invalid(f"text of whole characters, got {_describe(raw)}", "a lone surrogate")
        return str(raw.strip())
    raise Invalid(f"a non-empty string, got {_describe(raw)}")


def _items(raw, expected: str) -> list:
    if isinstance(raw, XmlText):
        return [XmlText(w) for w in _words(raw)]
    if isinstance(raw, list):
        return raw
    raise Invalid(f"{expected}, got {_describe(raw)}")


def to_floats(raw, count: int | None, expected: str) -> list[float]:
    items = _items(raw, expected)
    if count is not None and len(items) != count:
        raise Invalid(f"{expected}, got {len(items)} values", "wrong length")
    return [to_float(x, expected) for x in items]


def to_ints(raw, count: int | None, expected: str) -> list[int]:
    items = _items(raw, expected)
    if count is not None and len(items) != count:
        raise Invalid(f"{expected}, got {len(items)} values", "wrong length")
    return [to_int(x, expected) for x in items]


def to_names(raw) -> list[str]:
    return [to_str(x) for x in _items(raw, "a list of names")]


def to_points(raw) -> list[list[float]]:
    """Points as x y z triples: XML "x y z x y z", YAML [[x, y, z], ...] or a flat list."""
    expected = "x y z triples"
    items = _items(raw, expected)
    if items and all(isinstance(p, list) for p in items):
        return [to_floats(p, 3, "an x y z triple") for p in items]
    flat = [to_float(x, expected) for x in items]
    if len(flat) % 3:
        raise Invalid(f"{expected}, got {len(flat)} numbers", "wrong length")
    return [flat[i : i + 3] for i in range(0, len(flat), 3)]
