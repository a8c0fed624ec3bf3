"""Checking one mapping of a mission against a table of fields (mission/schema.py), and locating what is
wrong: the helpers that the validator (validate.py) and the `optimize` section's checks (optimize.py) share.

Every error names the file, the line (or the override that set the value), the key path, what was
expected and, for a misspelling, the closest valid name.
"""

from __future__ import annotations

import difflib

from swarm_evolve import registry
from swarm_evolve.errors import MissionError
from swarm_evolve.mission import values
from swarm_evolve.mission.schema import REQUIRED, Field

_SHOWN = 40  # characters of a user's key or value quoted in a message
# Far past any network the engine can hold (check_limits then names the parameter count); a 400-digit size
# would make that count too big for the float a message prints it as.
MAX_LAYER = 10**15


def _short(text: str) -> str:
    text = values.printable(text)
    return text if len(text) <= _SHOWN else text[: _SHOWN - 3] + "..."


def key_name(path: tuple) -> str:
    out = ""
    for part in path:
        part = part if isinstance(part, int) else _short(str(part))
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out or "(mission)"


def _number(value) -> str:
    """A value for a message: `:g` fails on ints too big for a float, and hides most of their digits."""
    if isinstance(value, int) and abs(value) >= 10**15:
        return f"{'-' if value < 0 else ''}{len(str(abs(value)))}-digit integer"
    return f"{value:g}"


class Context:
    def __init__(self, file: str, lines: dict, overrides: dict):
        self.file = file
        self.lines = lines
        self.overrides = overrides  # key path -> the override text that set it

    def where(self, path: tuple) -> tuple[str, int | None]:
        for i in range(len(path), -1, -1):
            if path[:i] in self.overrides:
                return f"{self.file}: override -O {self.overrides[path[:i]]}", None
            if path[:i] in self.lines:
                line = self.lines[path[:i]]
                return f"{self.file}:{line}", line
        return self.file, None

    def fail(self, path: tuple, problem: str, expected: str | None = None, options=(), value=None) -> MissionError:
        """An error at `path`; with `options`, the closest one to `value` (default: the key) is suggested."""
        where, line = self.where(path)
        message = f"{where}: {key_name(path)}: {problem}"
        if expected:
            message += f"; expected {expected}"
        probe = _short(str(value if value is not None else (path[-1] if path else "")))  # difflib is quadratic
        close = difflib.get_close_matches(str(probe), [str(o) for o in options], n=1) if options else []
        if close:
            message += f" (did you mean '{close[0]}'?)"
        return MissionError(message, file=self.file, line=line, key=key_name(path))

    def warn(self, path: tuple, problem: str, advice: str | None = None) -> str:
        """A warning at `path`, located and worded as an error is: legal, but likely not what was meant."""
        where, _ = self.where(path)
        return f"{where}: {key_name(path)}: {problem}" + (f"; {advice}" if advice else "")


def check_keys(ctx: Context, node, path: tuple, allowed: list[str], what: str) -> dict:
    if not isinstance(node, dict):
        raise ctx.fail(path, f"{what} must be a mapping", f"keys among {', '.join(allowed)}")
    for key in node:
        if key not in allowed:
            raise ctx.fail(path + (key,), "unknown key", "one of " + ", ".join(allowed), allowed)
    return node


def in_range(ctx: Context, path: tuple, value, lo, hi):
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        lo_text = "-inf" if lo is None or lo <= -1e299 else f"{lo:g}"
        hi_text = "inf" if hi is None or hi >= 1e299 else f"{hi:g}"
        raise ctx.fail(path, f"value {_number(value)} is out of range", f"a value in [{lo_text}, {hi_text}]")
    return value


def _scalar(ctx: Context, field: Field, raw, path: tuple):
    kind = field.kind
    if kind == "float":
        return in_range(ctx, path, values.to_float(raw), field.lo, field.hi)
    if kind == "int":
        return in_range(ctx, path, values.to_int(raw), field.lo, field.hi)
    if kind == "seed":
        return in_range(ctx, path, values.to_int(raw, "a non-negative integer"), 0, 2**64 - 1)
    if kind == "bool":
        return values.to_bool(raw)
    if kind == "strs":
        return tuple(values.to_names(raw))
    if kind == "str":
        text = values.to_str(raw)
        if field.choices and text not in field.choices:
            raise ctx.fail(path, f"'{text}' is not allowed", "one of " + ", ".join(field.choices))
        return text
    if kind == "vec3":
        return tuple(in_range(ctx, path, v, field.lo, field.hi) for v in values.to_floats(raw, 3, "three numbers x y z"))
    if kind == "interval":
        lo, hi = (in_range(ctx, path, v, field.lo, field.hi) for v in values.to_floats(raw, 2, "two numbers lo hi"))
        if lo > hi:
            raise ctx.fail(path, f"lower bound {lo:g} is above upper bound {hi:g}", "lo <= hi")
        return (lo, hi)
    if kind == "colour":
        return tuple(in_range(ctx, path, v, field.lo, field.hi) for v in values.to_ints(raw, 3, "three integers r g b"))
    if kind == "layers":
        layers = values.to_ints(raw, None, "a list of layer sizes")
        if len(layers) < 2 or min(layers) < 1:
            raise ctx.fail(path, "invalid layer sizes", "at least two positive sizes, input first")
        if max(layers) > MAX_LAYER:
            raise ctx.fail(path, f"layer size {_number(max(layers))} is out of range", f"sizes up to {MAX_LAYER}")
        return tuple(layers)
    if kind == "names":
        names = values.to_names(raw)
        known = registry.names(field.plugin_kind)
        for i, name in enumerate(names):
            if name not in known:
                raise ctx.fail(path + (i,), f"unknown {field.plugin_kind} '{name}'", "one of " + ", ".join(known),
                               options=known, value=name)
        return tuple(names)
    raise AssertionError(f"schema kind {kind}")


def checked_value(ctx: Context, field: Field, raw, path: tuple):
    try:
        return _scalar(ctx, field, raw, path)
    except values.Invalid as invalid:
        raise ctx.fail(path, invalid.problem, invalid.expected) from None


def section(ctx: Context, node, path: tuple, fields: tuple[Field, ...], what: str) -> dict:
    """Validates one mapping against `fields`; plugin, section and list fields are returned raw."""
    node = check_keys(ctx, node, path, [f.name for f in fields], what)
    out = {}
    for field in fields:
        if field.name not in node:
            if field.default is REQUIRED:
                raise ctx.fail(path, f"missing required key '{field.name}'", field.doc or field.kind)
            out[field.name] = field.default
        elif field.kind in ("section", "list", "plugin", "plugins"):
            out[field.name] = node[field.name]
        else:
            out[field.name] = checked_value(ctx, field, node[field.name], path + (field.name,))
    return out


def items(ctx: Context, node, path: tuple) -> list:
    if not isinstance(node, (list, tuple)):  # tuples are schema defaults
        raise ctx.fail(path, "must be a list", "a list of entries")
    return node
