"""Team and entity-group names, which become file and folder names.

A co-evolution run keeps a folder per team named by the team, and metrics columns, replays and viewers
carry group names. A name is therefore one plain path segment: letters, digits, `_`, `-` and `.`,
starting with a letter, a digit or `_` (so never `.`, `..`, a hidden file or an option-like `-x`), and at
most NAME_LIMIT characters. Team names may not differ only in case either: on a case-insensitive file
system (macOS, Windows) `Blue` and `blue` would share one folder.
"""

from __future__ import annotations

import re

NAME_LIMIT = 64
ALLOWED = f"letters, digits, '_', '-' and '.', starting with a letter, digit or '_', at most {NAME_LIMIT} characters"
_NAME = re.compile(rf"[A-Za-z0-9_][A-Za-z0-9_.-]{{0,{NAME_LIMIT - 1}}}")


def check_names(ctx, path: tuple, names: list[str], what: str, fold_case: bool = False) -> None:
    """Raises ctx.fail at the first entry of `path` whose name is not a plain file name; with `fold_case`, also
    at the first that equals an earlier one but for case."""
    folded: dict[str, str] = {}
    for i, name in enumerate(names):
        if not name:  # not given: the default (an entity group's <team>.<k>) is built from checked names
            continue
        if not _NAME.fullmatch(name):
            raise ctx.fail(path + (i, "name"), f"{what} name {name!r} cannot be a file name", ALLOWED)
        if fold_case:
            other = folded.setdefault(name.lower(), name)
            if other != name:
                raise ctx.fail(path + (i, "name"), f"{what} names '{other}' and '{name}' differ only in case, so "
                               f"they would share a folder on a case-insensitive file system", "names that differ "
                               "in more than case")
