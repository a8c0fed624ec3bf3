"""`-O key.path=value` overrides, applied to the raw tree before validation.

Path segments walk dicts by key and lists by index or by name: teams and policies by `name`,
entities by `team` (when one group has that team), interactions by `plugin`. Values are read as YAML
scalars or flow lists (by the missions' YAML rules), so `-O run.duration=60`, `-O run.dt=1e-6` and
`-O teams.blue.base=[0,0,0]` all work; text that is not valid YAML stays a string. An override changes
the one place it names, also where the file's YAML aliases share that section with others.
"""

from __future__ import annotations

import copy
import re

import yaml

from swarm_evolve.errors import MissionError
from swarm_evolve.mission.values import printable
from swarm_evolve.mission.yaml_text import load_value

_NAME_KEYS = ("name", "team", "plugin")


def parse_override(text: str, file: str) -> tuple[list[str], object]:
    key, sep, raw = text.partition("=")
    if not sep or not key.strip():
        raise MissionError(f"{file}: override -O {printable(text)}: expected key.path=value", file=file,
                           key=printable(key))
    try:
        value = load_value(raw) if raw.strip() else ""
    except yaml.YAMLError:
        value = raw
    return key.strip().split("."), value


def _select(node: list, segment: str, walked: str, text: str, file: str) -> int:
    walked, shown = printable(walked), printable(segment)
    if re.fullmatch(r"-?[0-9]{1,18}", segment):  # ASCII digits: isdigit() also takes "²" and "١"
        index = int(segment)
        if 0 <= index < len(node):
            return index
        raise MissionError(f"{file}: override -O {text}: {walked} has {len(node)} entries; index {index} is out of range",
                           file=file, key=walked)
    matches = [i for i, item in enumerate(node)
               if isinstance(item, dict) and any(str(item.get(k, "")) == segment for k in _NAME_KEYS)]
    if len(matches) == 1:
        return matches[0]
    if not matches:
        import difflib

        names = list(dict.fromkeys(str(item[k]) for item in node if isinstance(item, dict)
                                   for k in _NAME_KEYS if k in item))
        close = difflib.get_close_matches(segment, names, n=1)
        hint = f" (did you mean '{printable(close[0])}'?)" if close else ""
        raise MissionError(f"{file}: override -O {text}: {walked} has no entry named '{shown}'{hint}; expected an "
                           f"index or a name: {', '.join(printable(n) for n in names) or 'none'}", file=file, key=walked)
    raise MissionError(f"{file}: override -O {text}: {walked} has {len(matches)} entries named '{shown}'; use an index",
                       file=file, key=walked)


def apply_overrides(tree: dict, overrides: list[str], file: str) -> dict[tuple, str]:
    """Edits `tree` in place; returns the key path of each overridden value with its text."""
    located = {}
    for given in overrides:
        segments, value = parse_override(given, file)
        text = printable(given)  # as messages quote it
        node, path = tree, ()
        for depth, segment in enumerate(segments):
            last = depth == len(segments) - 1
            walked = printable(".".join(segments[: depth + 1]))
            if isinstance(node, list):
                key = _select(node, segment, ".".join(segments[:depth]) or "(mission)", text, file)
            elif isinstance(node, dict):
                key = segment
                if not last and key not in node:
                    node[key] = {}
            else:
                section = printable(".".join(segments[:depth]))
                raise MissionError(f"{file}: override -O {text}: {section} is a value, not a section",
                                   file=file, key=walked)
            path += (key,)
            if last:
                node[key] = value
            else:
                # A YAML alias shares one object between places; the override names one place, so the
                # sections on its path are copied before they are written to.
                child = node[key]
                if isinstance(child, (dict, list)):
                    child = node[key] = copy.copy(child)
                node = child
        located[path] = text
    return located
