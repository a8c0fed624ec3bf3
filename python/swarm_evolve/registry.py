"""The engine's plugin registry, seen from Python: one source of truth for validation, the CLI's
``--list-plugins`` and the docs."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

KINDS = ("motion", "controller", "autonomy", "safety", "weapon", "interaction", "metric", "end_condition")


@dataclass(frozen=True)
class ParamInfo:
    name: str
    type: str  # float | int | bool | choice | points
    default: tuple
    unit: str
    min: float
    max: float
    doc: str
    choices: tuple[str, ...]
    tunable: bool = False  # a mission's `optimize` section may train it (floats only)
    scale: float = 0.0     # its typical magnitude: the vector holds value / scale

    @property
    def default_value(self):
        """The default as a mission file would write it."""
        if self.type == "points":
            return [list(self.default[i : i + 3]) for i in range(0, len(self.default), 3)]
        value = self.default[0]
        if self.type == "int":
            return int(value)
        if self.type == "bool":
            return bool(value)
        if self.type == "choice":
            return self.choices[int(value)]
        return value


@dataclass(frozen=True)
class PluginInfo:
    kind: str
    name: str
    doc: str
    params: tuple[ParamInfo, ...]
    pairs_with: tuple[str, ...]

    def param(self, name: str) -> ParamInfo | None:
        return next((p for p in self.params if p.name == name), None)


@lru_cache(maxsize=1)
def plugins() -> tuple[PluginInfo, ...]:
    """Every registered plugin, in registration order."""
    from swarm_evolve import _core

    out = []
    for entry in _core.plugin_registry():
        params = tuple(
            ParamInfo(
                name=p["name"],
                type=p["type"],
                default=tuple(p["default"]),
                unit=p["unit"],
                min=p["min"],
                max=p["max"],
                doc=p["doc"],
                choices=tuple(p["choices"]),
                tunable=bool(p["tunable"]),
                scale=float(p["scale"]),
            )
            for p in entry["params"]
        )
        out.append(PluginInfo(entry["kind"], entry["name"], entry["doc"], params, tuple(entry["pairs_with"])))
    return tuple(out)


def names(kind: str) -> list[str]:
    return [p.name for p in plugins() if p.kind == kind]


def find(kind: str, name: str) -> PluginInfo | None:
    return next((p for p in plugins() if p.kind == kind and p.name == name), None)


def _format_range(p: ParamInfo) -> str:
    if p.type == "choice":
        return "one of " + ", ".join(p.choices)
    if p.type in ("bool", "points"):
        return ""
    lo = "" if p.min <= -1e299 else f"{p.min:g}"
    hi = "" if p.max >= 1e299 else f"{p.max:g}"
    return f"[{lo}, {hi}]" if lo or hi else ""


def describe(kind: str | None = None) -> str:
    """A readable table of every plugin and its parameters, or of one kind's plugins."""
    lines = []
    for kind in KINDS if kind is None else (kind,):
        lines.append(f"{kind}:")
        for plugin in (p for p in plugins() if p.kind == kind):
            pairs = f" (pairs with {', '.join(plugin.pairs_with)})" if plugin.pairs_with else ""
            lines.append(f"  {plugin.name}{pairs} - {plugin.doc}")
            for p in plugin.params:
                unit = f" {p.unit}" if p.unit else ""
                span = _format_range(p)
                span = f" {span}" if span else ""
                doc = f"  {p.doc}" if p.doc else ""
                if p.tunable:
                    doc += f"  [tunable, scale {p.scale:g}]"
                lines.append(f"      {p.name}: {p.type} = {p.default_value!r}{unit}{span}{doc}")
    return "\n".join(lines)
