"""The missions that ship with the package, and bare mission names: `swarm-run base_attack` finds
base_attack.xml among them, while a path (anything that exists, or has a folder or a suffix) is a path.

Installed, the missions are package data in swarm/missions (CMakeLists.txt copies them from the top-level
missions/ folder, their one source); run from a source checkout, they are that missions/ folder itself.
"""

from __future__ import annotations

from pathlib import Path

import swarm_evolve

SUFFIXES = (".xml", ".yaml")  # a name with both files means the .xml (the README's)


def missions_dir() -> Path:
    package = Path(swarm_evolve.__file__).resolve().parent
    packaged = package / "missions"
    return packaged if packaged.is_dir() else package.parents[1] / "missions"


def packaged_missions() -> dict[str, list[Path]]:
    """Mission name -> its files in the package, in SUFFIXES order."""
    folder = missions_dir()
    found: dict[str, list[Path]] = {}
    for suffix in SUFFIXES:
        for path in sorted(folder.glob(f"*{suffix}")) if folder.is_dir() else []:
            found.setdefault(path.stem, []).append(path)
    return dict(sorted(found.items()))


def resolve_mission(name: str) -> str:
    """A packaged mission's path for a bare name (e.g. base_attack or base_attack.yaml); anything else as it is,
    so a missing path still gets the loader's "mission file not found"."""
    path = Path(name)
    try:
        if path.exists() or len(path.parts) != 1:
            return name
        folder = missions_dir()
        for candidate in ([folder / name] if path.suffix else [folder / f"{name}{s}" for s in SUFFIXES]):
            if candidate.is_file():
                return str(candidate)
    except OSError:  # a name the system refuses (over 255 bytes): the loader says so with the name
        pass
    return name


def describe() -> str:
    """The --list-missions text: each name, its formats and the first line of its description."""
    lines = [f"missions in {missions_dir()} (run one with: swarm-run NAME):"]
    for name, paths in packaged_missions().items():
        formats = ", ".join(p.suffix for p in paths)
        lines.append(f"  {name:<22}{formats:<14}{_summary(paths[-1])}")
    return "\n".join(lines)


def _summary(path: Path) -> str:
    """The first comment line of a YAML mission: what the mission is."""
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            return line.lstrip("# ").strip()
        if line.strip():
            break
    return ""
