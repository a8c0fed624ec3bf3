"""Tacview export: a replay as an ACMI 2.2 flight recording (plain text, or zipped as .zip.acmi).

Tacview's conventions (Technical Reference - ACMI flight recordings 2.2) against the replay's (docs/replay.md):
- position: the replay is a flat ENU world in metres. Each object uses the flat-world transform
  `T=Lon|Lat|Alt|Roll|Pitch|Yaw|U|V|Heading`: U, V are the native x (east) and y (north) in metres, and
  Lon/Lat place the flat world on Tacview's sphere (radius: the WGS84 semi-major axis) around the reference
  point, offsets from ReferenceLongitude/ReferenceLatitude. Altitude is metres above sea level, so the
  default reference point is over open sea, where that equals the replay's height above its flat ground.
- roll: Tacview's is positive rolling right (right wing down), the NED phi. The replay publishes -phi
  (positive = left wing down, so that a positive roll turns counter-clockwise), so Roll = -roll.
- pitch: both positive nose up.
- yaw: Tacview's is clockwise from north; the replay's is counter-clockwise from east, so Yaw = 90 - yaw.
  Heading (the yaw in the flat world) is the same number, since the flat world's north is Tacview's north.
Angles are in degrees. Object ids are hexadecimal: bases 1..M, agents M+1..M+N (replay row + M + 1).
Allied teams share a coalition (`team_coalition` in the replay; each team keeps its colour), an agent's
Group= is its entity group, and a shot, which the gun resolves at once (no projectile to track), is an
`Event=Message` naming the shooter and the target.
"""

from __future__ import annotations

import io
import math
import zipfile
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Mapping

import numpy as np

EARTH_RADIUS = 6378137.0  # m: Tacview treats the Earth as a sphere of the WGS84 semi-major axis
DEFAULT_ORIGIN = (36.0, -125.0)  # lat, lon: the Pacific off California, open sea at altitude 0
REFERENCE_TIME = "2000-01-01T00:00:00Z"  # replays carry no date; the recording's clock starts here
# Tacview's named colours (it accepts no RGB) and the hue each stands for, to pick the team's nearest one.
COLOURS = {"Red": 0, "Orange": 30, "Yellow": 60, "Green": 120, "Cyan": 180, "Blue": 225, "Violet": 280}


def acmi_type(kind: str) -> str:
    """Tacview's object type for a motion model: rotorcraft for quadrotors, fixed wing for aircraft."""
    if "quad" in kind or "rotor" in kind:
        return "Air+Rotorcraft"
    if "aircraft" in kind or "wing" in kind:
        return "Air+FixedWing"
    return "Air"


def nearest_colour(rgb) -> str:
    """The Tacview colour whose hue is closest to the team's; grey teams get Blue (there is no grey)."""
    r, g, b = (float(v) / 255.0 for v in rgb)
    high, low = max(r, g, b), min(r, g, b)
    if high - low < 1e-6:
        return "Blue"
    if high == r:
        hue = 60.0 * (((g - b) / (high - low)) % 6.0)
    elif high == g:
        hue = 60.0 * ((b - r) / (high - low) + 2.0)
    else:
        hue = 60.0 * ((r - g) / (high - low) + 4.0)
    return min(COLOURS, key=lambda name: min(abs(hue - COLOURS[name]), 360.0 - abs(hue - COLOURS[name])))


def transform(pos: np.ndarray, att: np.ndarray, origin_lat: float) -> np.ndarray:
    """(..., 3) ENU positions and replay attitudes -> (..., 9) T= fields, offsets from the reference point."""
    out = np.empty(pos.shape[:-1] + (9,))
    out[..., 0] = np.degrees(pos[..., 0] / (EARTH_RADIUS * math.cos(math.radians(origin_lat))))
    out[..., 1] = np.degrees(pos[..., 1] / EARTH_RADIUS)
    out[..., 2] = pos[..., 2]
    out[..., 3] = -np.degrees(att[..., 0])
    out[..., 4] = np.degrees(att[..., 1])
    out[..., 5] = (90.0 - np.degrees(att[..., 2])) % 360.0
    out[..., 6] = pos[..., 0]
    out[..., 7] = pos[..., 1]
    out[..., 8] = out[..., 5]
    return out


# Decimals per T= field: 1e-7 degree of latitude is about 1 cm, as are the 2 decimals of metres.
_DECIMALS = (7, 7, 2, 1, 1, 1, 2, 2, 1)


def _fields(values: np.ndarray) -> list[str]:
    return [f"{round(v, d) + 0.0:.{d}f}" for v, d in zip(values, _DECIMALS)]  # + 0.0: no "-0.0"


def _text(value: str) -> str:
    """A text property value: commas escaped, as the format requires."""
    return str(value).replace(",", "\\,")


def acmi_text(replay: Mapping[str, Any], every: int = 1, origin: tuple[float, float] = DEFAULT_ORIGIN,
              recorded: datetime | None = None) -> str:
    """The ACMI 2.2 text of a validated replay, sampling every `every`-th recorded step for the tracks.

    Events keep their own times: a kill or collision is `Event=Destroyed` for each agent it destroys (with
    the shooter, or the other aircraft, as the second object), followed by the object's removal; a base hit
    is an `Event=Message` naming the base and the agent, followed by the agent's removal; a shot is an
    `Event=Message` naming shooter and target. RecordingTime is `recorded` (default: now), the wall-clock
    time of the export, since the replay's clock starts at ReferenceTime.
    """
    lat0, lon0 = origin
    t, pos, att, alive = replay["t"], replay["pos"], replay["att"], replay["alive"]
    names = [str(n) for n in replay["team_names"]]
    team = [str(n) for n in replay["team"]]
    colour = {name: nearest_colour(rgb) for name, rgb in zip(names, replay["team_colour"])}
    coalition = dict(zip(names, (str(c) for c in replay.get("team_coalition", names))))
    group = [str(g) for g in replay.get("group", team)]
    M = len(names)
    agent_id = [format(M + 1 + i, "x") for i in range(len(team))]
    base_id = [format(1 + m, "x") for m in range(M)]
    label = [f"{team[i]} {i}" for i in range(len(team))]

    # (time, order, line): order keeps a frame's state before its events and each event before a removal.
    lines: list[tuple[float, int, str]] = []
    for m, name in enumerate(names):
        base = replay["team_base"][m]
        lon, lat, alt = transform(base[None], np.zeros((1, 3)), lat0)[0][:3]
        lines.append((float(t[0]), 0, f"{base_id[m]},T={lon:.7f}|{lat:.7f}|{alt:.2f}|{base[0]:.2f}|{base[1]:.2f},"
                      f"Type=Ground+Static+Building,Name={_text(name)} base,Coalition={_text(coalition[name])},"
                      f"Color={colour[name]},Radius={float(replay['team_base_radius'][m]):.1f}"))

    death = _death_times(replay)
    rows = range(0, len(t), every)
    fields = transform(pos[::every], att[::every], lat0)
    drawn = alive[::every] & np.isfinite(fields).all(axis=2)
    for i in range(len(team)):
        previous = None
        for k, row in enumerate(rows):
            if not drawn[k, i] or t[row] >= death.get(i, math.inf):
                continue
            now = _fields(fields[k, i])
            if previous is None:
                header = (f",Type={acmi_type(str(replay['kind'][i]))},Name={_text(replay['kind'][i])},"
                          f"CallSign={_text(label[i])},Coalition={_text(coalition[team[i]])},"
                          f"Group={_text(group[i])},"
                          f"Color={colour[team[i]]}")
                lines.append((float(t[row]), 0, f"{agent_id[i]},T={'|'.join(now)}{header}"))
            elif now != previous:
                # Components that did not change are left empty, as the format allows.
                changed = [a if a != b else "" for a, b in zip(now, previous)]
                lines.append((float(t[row]), 0, f"{agent_id[i]},T={'|'.join(changed)}"))
            previous = now
        # An agent that leaves without a kill or collision (removed as non-finite) leaves cleanly.
        lived = np.flatnonzero(alive[:, i])
        if i in death:
            lines.append((death[i], 2, f"-{agent_id[i]}"))
        elif lived.size and lived[-1] + 1 < len(t):
            gone = float(t[lived[-1] + 1])
            lines.append((gone, 1, f"0,Event=LeftArea|{agent_id[i]}|"))
            lines.append((gone, 2, f"-{agent_id[i]}"))

    for ts, shooter, target, hit in zip(replay["shot_t"], replay["shot_shooter"], replay["shot_target"],
                                        replay["shot_hit"]):
        lines.append((float(ts), 1, f"0,Event=Message|{agent_id[shooter]}|{agent_id[target]}|"
                      f"{_text(label[shooter])} fired at {_text(label[target])}: {'hit' if hit else 'missed'}"))
    # The destroyed object first, then the one that destroyed it (Tacview credits the kill to the second).
    for tk, killer, victim in zip(replay["kill_t"], replay["kill_killer"], replay["kill_victim"]):
        lines.append((float(tk), 1, f"0,Event=Destroyed|{agent_id[victim]}|{agent_id[killer]}|"
                      f"{_text(label[victim])} shot down by {_text(label[killer])}"))
    for tc, a, b, kind in zip(replay["collision_t"], replay["collision_a"], replay["collision_b"],
                              replay["collision_kind"]):
        if b < 0:
            lines.append((float(tc), 1, f"0,Event=Destroyed|{agent_id[a]}|{_text(label[a])} crashed into the "
                                        f"ground"))
            continue
        for victim, other in ((a, b), (b, a)):
            lines.append((float(tc), 1, f"0,Event=Destroyed|{agent_id[victim]}|{agent_id[other]}|"
                          f"{_text(label[victim])}: {kind} collision with {_text(label[other])}"))
    for th, agent, hit_team in zip(replay["base_hit_t"], replay["base_hit_agent"], replay["base_hit_team"]):
        lines.append((float(th), 1, f"0,Event=Message|{base_id[hit_team]}|{agent_id[agent]}|"
                      f"{_text(label[agent])} hit the {_text(names[hit_team])} base"))

    out = io.StringIO()
    out.write("\ufeffFileType=text/acmi/tacview\nFileVersion=2.2\n")
    out.write(f"0,ReferenceTime={REFERENCE_TIME}\n0,ReferenceLongitude={lon0:.7f}\n0,ReferenceLatitude={lat0:.7f}\n")
    from swarm_evolve import __version__

    recorded = recorded or datetime.now(timezone.utc)
    out.write(f"0,RecordingTime={recorded.astimezone(timezone.utc).strftime('%Y-%m-%dT%H:%M:%SZ')}\n")
    out.write(f"0,DataSource=swarm,DataRecorder=swarm-evolve {__version__},Title={_text(replay['mission'])}\n")
    frame = None
    for time, _, line in sorted(lines, key=lambda item: (item[0], item[1])):
        if time != frame:
            out.write(f"#{time:.4f}".rstrip("0").rstrip(".") + "\n")
            frame = time
        out.write(line + "\n")
    return out.getvalue()


def _death_times(replay: Mapping[str, Any]) -> dict[int, float]:
    """Agent row -> the time of the first kill, collision or base hit (the engine removes the agent that hits a
    base) that ended it."""
    death: dict[int, float] = {}
    pairs = list(zip(replay["kill_t"], replay["kill_victim"]))
    pairs += list(zip(replay["base_hit_t"], replay["base_hit_agent"]))
    pairs += list(zip(replay["collision_t"], replay["collision_a"]))
    pairs += [(tc, b) for tc, b in zip(replay["collision_t"], replay["collision_b"]) if b >= 0]
    for time, victim in pairs:
        death[int(victim)] = min(death.get(int(victim), math.inf), float(time))
    return death


def write_acmi(replay: Mapping[str, Any], path: str | Path, every: int = 1,
               origin: tuple[float, float] = DEFAULT_ORIGIN, zipped: bool = False) -> Path:
    """Write the recording to `path`: UTF-8 text, or a zip archive holding one .txt.acmi (Tacview opens both)."""
    text = acmi_text(replay, every, origin)
    path = Path(path)
    if zipped:
        inner = Path(str(replay["mission"]) or "replay").name + ".txt.acmi"
        with zipfile.ZipFile(path, "w", compression=zipfile.ZIP_DEFLATED) as archive:
            archive.writestr(inner, text.encode("utf-8"))
    else:
        path.write_text(text, encoding="utf-8")
    return path
