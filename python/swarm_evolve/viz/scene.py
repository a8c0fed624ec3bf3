"""What is drawn on each output frame, independent of how it is drawn (Pillow raster or the HTML player).

Both renderers take one Scene so that a GIF, an MP4 and the HTML player show the same frames, the same
fixed axes and the same events at the same moments.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

# How long (replay seconds) a shot line and a base-hit flash stay on screen. A shot lasts one step in the
# engine; without persistence it would be invisible at any frame stride that skips its step.
SHOT_PERSIST_S = 0.3
BASE_HIT_PERSIST_S = 1.0
# A kill's line from the shooter to the victim stays longer than the shot, long enough to see who did it.
KILL_LINE_PERSIST_S = 1.0

# Altitude colormap: viridis sampled at 9 evenly spaced points, interpolated linearly. Perceptually ordered
# and readable by colour-blind viewers, and it needs no matplotlib.
COLORMAP = (
    (68, 1, 84), (71, 44, 122), (59, 81, 139), (44, 113, 142), (33, 144, 141),
    (39, 173, 129), (92, 200, 99), (170, 220, 50), (253, 231, 37),
)


# Colours (RGB) of everything that is not a team colour or an altitude; the HTML player gets the same ones.
BACKGROUND = (244, 244, 241)
PANEL = (255, 255, 255)
BORDER = (170, 170, 170)
GRID = (230, 230, 230)
MUTED = (110, 110, 110)
TEXT = (25, 25, 25)
GROUND = (140, 105, 60)
SHOT_HIT = (240, 120, 0)
SHOT_MISS = (150, 150, 150)
KILL = (0, 0, 0)
COLLISION = (130, 40, 150)
BASE_FLASH = (255, 185, 0)


@dataclass(frozen=True)
class Rect:
    x: float
    y: float
    w: float
    h: float


@dataclass(frozen=True)
class Layout:
    """Pixel rectangles of one output frame: a header line, the top view, the side view and a legend strip."""

    width: int
    height: int
    font_px: int
    header: Rect
    top: Rect
    side: Rect
    legend: Rect


@dataclass(frozen=True)
class View:
    """World-to-pixel mapping shared by the two views: equal x and y scale in the top view, and the same x
    mapping in the side view so a column of pixels is one x in both. z gets its own scale so a 300 m
    altitude band is not flattened under a 2 km wide field."""

    centre_x: float
    centre_y: float
    scale: float
    z_low: float
    z_scale: float

    def top(self, layout: Layout, x, y):
        top = layout.top
        return (top.x + top.w / 2 + (x - self.centre_x) * self.scale,
                top.y + top.h / 2 - (y - self.centre_y) * self.scale)

    def side(self, layout: Layout, x, z):
        side = layout.side
        return (side.x + side.w / 2 + (x - self.centre_x) * self.scale,
                side.y + side.h - (z - self.z_low) * self.z_scale)


@dataclass(frozen=True)
class Shots:
    first: np.ndarray  # (S,) first output frame showing the shot
    last: np.ndarray  # (S,) first output frame no longer showing it
    hit: np.ndarray  # (S,) bool
    a: np.ndarray  # (S,3) shooter position at the shot
    b: np.ndarray  # (S,3) target position at the shot


@dataclass(frozen=True)
class Marks:
    """Collisions: a marker that stays from its frame to the end, where it happened."""

    first: np.ndarray  # (K,)
    pos: np.ndarray  # (K,3)


@dataclass(frozen=True)
class Kills:
    """Each kill's marker (kept to the end, in the victim's team colour) and, for KILL_LINE_PERSIST_S, a line
    from its shooter (in the shooter's team colour): the engine records both agents of every kill."""

    first: np.ndarray  # (K,) first output frame showing the kill
    last: np.ndarray  # (K,) first output frame without the line
    pos: np.ndarray  # (K,3) victim position at the kill
    victim_team: np.ndarray  # (K,) index into team_names
    killer: np.ndarray  # (K,) agent row of the shooter
    killer_pos: np.ndarray  # (K,3) shooter position at the kill
    killer_team: np.ndarray  # (K,)


@dataclass(frozen=True)
class BaseHits:
    first: np.ndarray  # (B,)
    last: np.ndarray  # (B,)
    team: np.ndarray  # (B,) index of the base that was hit


@dataclass(frozen=True)
class Scene:
    mission: str
    rows: np.ndarray  # (F,) replay rows shown, one per output frame
    t: np.ndarray  # (F,)
    pos: np.ndarray  # (F,N,3)
    yaw: np.ndarray  # (F,N)
    alive: np.ndarray  # (F,N) alive and with finite position: what gets drawn
    team_index: np.ndarray  # (N,) row of the agent's team in team_names
    kind: list[str]  # (N,) motion model names
    team_names: tuple[str, ...]
    team_colour: np.ndarray  # (M,3) uint8
    team_base: np.ndarray  # (M,3)
    team_base_radius: np.ndarray  # (M,)
    x_range: tuple[float, float]
    y_range: tuple[float, float]
    z_range: tuple[float, float]
    shots: Shots
    kills: Kills
    collisions: Marks
    base_hits: BaseHits
    frame_dt: float  # replay seconds between output frames
    tally: np.ndarray  # (F,M,2) per team, kills and base hits so far
    # (F,M) each team's score by the mission's metric had the episode ended at the frame, and (M,) the score
    # at the replay's last step, the one swarm-run prints; None for replays recorded without `score`.
    score: np.ndarray | None = None
    final_score: np.ndarray | None = None
    # (M,) each team's entity group names, from replays that hold them (`group_names`); the legend lists
    # them under teams with several groups.
    team_groups: tuple[tuple[str, ...], ...] = ()

    @property
    def n_frames(self) -> int:
        return len(self.rows)

    def counts(self, frame: int) -> np.ndarray:
        """(M,) agents alive per team at an output frame."""
        return np.bincount(self.team_index[self.alive[frame]], minlength=len(self.team_names))

    def team_label(self, frame: int, team: int) -> str:
        """A team's entry in the header: live agents, its running score (the final one on the last frame)
        and its kills and base hits so far. The HTML player writes the same text (player_flat.py)."""
        total = int(np.count_nonzero(self.team_index == team))
        alive = int(np.count_nonzero(self.alive[frame] & (self.team_index == team)))
        kills, hits = (int(v) for v in self.tally[frame, team])
        label = f"{self.team_names[team]} {alive}/{total}"
        if self.score is not None:
            last = frame == self.n_frames - 1
            value = self.final_score[team] if last else self.score[frame, team]
            label += f"  {'final score' if last else 'score'} {value:.3f}"
        return f"{label}  ({kills} kills, {hits} base hits)"

    def kill_lines(self, frame: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(kills, shooter ends (L,3), victim ends (L,3)) of the kill lines shown at an output frame. The
        shooter end follows the shooter while it lives, so the line ends on its glyph."""
        k = np.flatnonzero((self.kills.first <= frame) & (frame < self.kills.last))
        killer = self.kills.killer[k]
        a = np.where(self.alive[frame, killer][:, None], self.pos[frame, killer], self.kills.killer_pos[k])
        return k, a, self.kills.pos[k]


def _team_groups(replay: dict[str, Any], names: list[str]) -> tuple[tuple[str, ...], ...]:
    """Each team's group names in group order, from the replay's per-agent `group`; () without one."""
    if "group" not in replay:
        return ()
    groups: list[list[str]] = [[] for _ in names]
    for team, group in zip(replay["team"], replay["group"]):
        members = groups[names.index(str(team))]
        if str(group) not in members:
            members.append(str(group))
    return tuple(tuple(g) for g in groups)


def frame_rows(n_steps: int, every: int) -> np.ndarray:
    """Replay rows shown for a stride: 0, every, 2*every, ...; ceil(n_steps / every) frames."""
    return np.arange(0, n_steps, every)


def build_scene(replay: dict[str, Any], every: int = 1) -> Scene:
    """Select the frames of a validated replay and place its events on them."""
    rows = frame_rows(len(replay["t"]), every)
    t_all = replay["t"]
    frame_t = t_all[rows]
    pos = replay["pos"][rows]
    # A non-finite position means the engine failed that agent; it cannot be drawn, so it counts as gone.
    alive = replay["alive"][rows] & np.isfinite(pos).all(axis=2)
    frame_dt = float(np.median(np.diff(frame_t))) if len(rows) > 1 else replay["dt"] * every
    frame_dt = frame_dt if frame_dt > 0 else replay["dt"] * every
    names = [str(n) for n in replay["team_names"]]
    x_range, y_range, z_range = _extents(replay)

    def at(event_t, agents):
        return replay["pos"][_nearest_rows(t_all, event_t), agents]

    def first(event_t):
        # The first output frame at or after the event, so an event is never shown before it happens.
        return np.searchsorted(frame_t, event_t - 1e-9, side="left")

    shot_first = first(replay["shot_t"])
    kill_first = first(replay["kill_t"])
    base_first = first(replay["base_hit_t"])
    team_index = np.array([names.index(str(n)) for n in replay["team"]], dtype=np.int64)
    killer, victim = replay["kill_killer"], replay["kill_victim"]
    # Each event adds 1 from its first frame on: a difference array over frames, summed up.
    tally = np.zeros((len(rows) + 1, len(names), 2), dtype=np.int64)
    np.add.at(tally, (kill_first, team_index[killer], 0), 1)
    np.add.at(tally, (base_first, team_index[replay["base_hit_agent"]], 1), 1)
    tally = np.cumsum(tally, axis=0)[:-1]
    score = replay.get("score")
    return Scene(
        mission=replay["mission"],
        rows=rows,
        t=frame_t,
        pos=np.where(alive[:, :, None], pos, 0.0),
        yaw=np.nan_to_num(replay["att"][rows][:, :, 2]),
        alive=alive,
        team_index=team_index,
        kind=[str(k) for k in replay["kind"]],
        team_names=tuple(names),
        team_colour=replay["team_colour"],
        team_base=replay["team_base"],
        team_base_radius=replay["team_base_radius"],
        x_range=x_range,
        y_range=y_range,
        z_range=z_range,
        shots=Shots(
            first=shot_first,
            last=shot_first + _persist_frames(SHOT_PERSIST_S, frame_dt),
            hit=replay["shot_hit"],
            a=at(replay["shot_t"], replay["shot_shooter"]),
            b=at(replay["shot_t"], replay["shot_target"]),
        ),
        kills=Kills(
            first=kill_first,
            last=kill_first + _persist_frames(KILL_LINE_PERSIST_S, frame_dt),
            pos=at(replay["kill_t"], victim),
            victim_team=team_index[victim],
            killer=killer,
            killer_pos=at(replay["kill_t"], killer),
            killer_team=team_index[killer],
        ),
        collisions=Marks(first=first(replay["collision_t"]), pos=at(replay["collision_t"], replay["collision_a"])),
        base_hits=BaseHits(
            first=base_first,
            last=base_first + _persist_frames(BASE_HIT_PERSIST_S, frame_dt),
            team=replay["base_hit_team"],
        ),
        frame_dt=frame_dt,
        tally=tally,
        score=None if score is None else score[rows],
        final_score=None if score is None else score[-1],
        team_groups=_team_groups(replay, names),
    )


TEAMS_PER_HEADER_LINE = 2


def make_layout(width: int, height: int, n_teams: int = 2) -> Layout:
    """The frame's rectangles. The header has a line for the mission and clock, then a line per two teams
    (each team's count, score, kills and base hits). The HTML player lays out its window with the same rule
    (makeLayout in player_page.py; a test keeps the two equal)."""
    font_px = max(9, _half_up(height / 42))
    pad = max(4, _half_up(width / 160))
    header_lines = 1 + -(-max(n_teams, 1) // TEAMS_PER_HEADER_LINE)
    header_h = _half_up(font_px * (0.4 + 1.4 * header_lines))
    legend_w = max(56, _half_up(width * 0.11))
    body_h = height - header_h - 3 * pad
    top_h = _half_up(body_h * 0.72)
    panel_w = width - legend_w - 3 * pad
    return Layout(
        width=width,
        height=height,
        font_px=font_px,
        header=Rect(pad, 0, width - 2 * pad, header_h),
        top=Rect(pad, header_h + pad, panel_w, top_h),
        side=Rect(pad, header_h + 2 * pad + top_h, panel_w, body_h - top_h),
        legend=Rect(2 * pad + panel_w, header_h + pad, legend_w, body_h + pad),
    )


def fit_view(scene: Scene, layout: Layout) -> View:
    """The whole-replay view: every position and base fits, at one scale for all frames (no jitter)."""
    (x0, x1), (y0, y1), (z0, z1) = scene.x_range, scene.y_range, scene.z_range
    scale = min(layout.top.w / (x1 - x0), layout.top.h / (y1 - y0))
    return View((x0 + x1) / 2, (y0 + y1) / 2, scale, z0, layout.side.h / (z1 - z0))


def altitude_colours(z: np.ndarray, z_range: tuple[float, float]) -> np.ndarray:
    """(n,) altitudes -> (n,3) uint8 colours of COLORMAP, z_range[0] at its first colour."""
    anchors = np.asarray(COLORMAP, dtype=float)
    u = np.clip((np.asarray(z, dtype=float) - z_range[0]) / (z_range[1] - z_range[0]), 0.0, 1.0)
    grid = np.linspace(0.0, 1.0, len(anchors))
    return np.stack([np.interp(u, grid, anchors[:, c]) for c in range(3)], axis=-1).round().astype(np.uint8)


def nice_ticks(low: float, high: float, target: int = 5) -> np.ndarray:
    """Round-numbered tick positions (1, 2 or 5 times a power of ten apart) inside [low, high]."""
    raw = (high - low) / max(target, 1)
    power = 10.0 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1, 2, 5, 10) if m * power >= raw)
    return np.arange(math.ceil(low / step) * step, high + 1e-9 * step, step)


def _extents(replay: dict[str, Any]):
    """Axis ranges from every live position and every base (with its radius), plus a margin. The z range
    starts just below the ground (or the lowest point, if something flew lower) so the side view always
    shows z=0."""
    pos = replay["pos"][replay["alive"]]
    pos = pos[np.isfinite(pos).all(axis=1)]
    base, radius = replay["team_base"], replay["team_base_radius"]
    lows = np.concatenate([pos, base - radius[:, None]]).min(axis=0)
    highs = np.concatenate([pos, base + radius[:, None]]).max(axis=0)
    ranges = []
    for axis in range(3):
        low, high = float(lows[axis]), float(highs[axis])
        margin = max(0.05 * (high - low), 10.0)
        if axis == 2:
            low = min(float(pos[:, 2].min()), 0.0) if len(pos) else 0.0
            # A thin band below the lowest point keeps the ground line off the panel border.
            ranges.append((low - 0.03 * (high + margin - low), high + margin))
        else:
            ranges.append((low - margin, high + margin))
    return tuple(ranges)


def _nearest_rows(t: np.ndarray, event_t: np.ndarray) -> np.ndarray:
    right = np.clip(np.searchsorted(t, event_t), 0, len(t) - 1)
    left = np.clip(right - 1, 0, len(t) - 1)
    return np.where(np.abs(t[left] - event_t) <= np.abs(t[right] - event_t), left, right)


def _half_up(x: float) -> int:
    """Rounds halves up, as JavaScript's Math.round does, so the player's layout is this one to the pixel."""
    return math.floor(x + 0.5)


def _persist_frames(seconds: float, frame_dt: float) -> int:
    return max(1, round(seconds / frame_dt))
