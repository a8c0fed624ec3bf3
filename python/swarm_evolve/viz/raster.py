"""Drawing Scene frames as Pillow images (used for GIF and MP4 output).

Everything that does not change over the replay (panels, grid, bases, legend) is drawn once into a
background image; each frame copies it and adds only agents, events and the header.
"""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw, ImageFont

from swarm_evolve.viz.scene import (
    BACKGROUND, BASE_FLASH, BORDER, COLLISION, GRID, GROUND, KILL, MUTED, PANEL, SHOT_HIT, SHOT_MISS, TEXT, Scene,
    TEAMS_PER_HEADER_LINE, altitude_colours, fit_view, make_layout, nice_ticks,
)


class FrameRenderer:
    """Draws frame f of a Scene at a fixed pixel size; `frame(f)` returns a new RGB image."""

    def __init__(self, scene: Scene, width: int, height: int):
        self.scene = scene
        self.layout = make_layout(width, height, len(scene.team_names))
        self.view = fit_view(scene, self.layout)
        self.font = ImageFont.load_default(size=self.layout.font_px)
        self.small_px = max(8, round(self.layout.font_px * 0.8))
        self.small = ImageFont.load_default(size=self.small_px)
        self.radius = max(2, round(self.layout.font_px * 0.35))
        # Enough decimals that two output frames never show the same clock.
        self.decimals = min(3, max(1, math.ceil(-math.log10(scene.frame_dt))))
        self.background = self._background()

    def frame(self, f: int) -> Image.Image:
        image = self.background.copy()
        draw = ImageDraw.Draw(image)
        self._base_flashes(draw, f)
        self._marks(draw, f)
        self._kill_lines(draw, f)
        self._shots(draw, f)
        self._agents(draw, f)
        self._header(draw, f)
        return image

    # -- per frame --------------------------------------------------------------------------------------

    def _header(self, draw: ImageDraw.ImageDraw, f: int) -> None:
        """The mission and clock on the first line; then each team's entry, two to a line (make_layout)."""
        s, box, px = self.scene, self.layout.header, self.layout.font_px
        final = "   final result" if f == s.n_frames - 1 else ""
        draw.text((box.x, box.y + 0.4 * px), f"{s.mission}   t = {s.t[f]:.{self.decimals}f} s   "
                  f"frame {f + 1}/{s.n_frames}{final}", fill=TEXT, font=self.font)
        for k, colour in enumerate(s.team_colour):
            line, column = divmod(k, TEAMS_PER_HEADER_LINE)
            draw.text((box.x + column * box.w / TEAMS_PER_HEADER_LINE, box.y + (0.4 + 1.4 * (line + 1)) * px),
                      s.team_label(f, k), fill=tuple(int(c) for c in colour), font=self.font)

    def _agents(self, draw: ImageDraw.ImageDraw, f: int) -> None:
        s, lay, view, r = self.scene, self.layout, self.view, self.radius
        live = np.flatnonzero(s.alive[f])
        # Lowest first, so higher agents are drawn on top in the top view.
        live = live[np.argsort(s.pos[f, live, 2], kind="stable")]
        fills = altitude_colours(s.pos[f, live, 2], s.z_range)
        for agent, fill in zip(live, fills):
            x, y, z = s.pos[f, agent]
            colour = tuple(int(c) for c in s.team_colour[s.team_index[agent]])
            px, py = view.top(lay, x, y)
            tick = 2.6 * r  # heading tick length
            yaw = s.yaw[f, agent]
            draw.line([(px, py), (px + tick * math.cos(yaw), py - tick * math.sin(yaw))], fill=colour, width=2)
            draw.ellipse([px - r, py - r, px + r, py + r], fill=tuple(int(c) for c in fill), outline=colour,
                         width=2)
            sx, sz = view.side(lay, x, z)
            draw.ellipse([sx - r + 1, sz - r + 1, sx + r - 1, sz + r - 1], fill=colour)

    def _shots(self, draw: ImageDraw.ImageDraw, f: int) -> None:
        s, lay, view = self.scene, self.layout, self.view
        shown = np.flatnonzero((s.shots.first <= f) & (f < s.shots.last))
        for i in shown[np.argsort(s.shots.hit[shown], kind="stable")]:  # hits over misses
            a, b = s.shots.a[i], s.shots.b[i]
            colour, width = (SHOT_HIT, 2) if s.shots.hit[i] else (SHOT_MISS, 1)
            draw.line([view.top(lay, a[0], a[1]), view.top(lay, b[0], b[1])], fill=colour, width=width)
            draw.line([view.side(lay, a[0], a[2]), view.side(lay, b[0], b[2])], fill=colour, width=width)

    def _kill_lines(self, draw: ImageDraw.ImageDraw, f: int) -> None:
        # Under the shots: the hit that made the kill lies on the same segment and keeps its own colour.
        s, lay, view = self.scene, self.layout, self.view
        kills, a, b = s.kill_lines(f)
        for k, (ax, ay, az), (bx, by, bz) in zip(kills, a, b):
            colour = tuple(int(c) for c in s.team_colour[s.kills.killer_team[k]])
            draw.line([view.top(lay, ax, ay), view.top(lay, bx, by)], fill=colour, width=3)
            draw.line([view.side(lay, ax, az), view.side(lay, bx, bz)], fill=colour, width=3)

    def _marks(self, draw: ImageDraw.ImageDraw, f: int) -> None:
        s, lay, view, r = self.scene, self.layout, self.view, self.radius + 1
        shown = s.kills.first <= f
        for (x, y, z), team in zip(s.kills.pos[shown], s.kills.victim_team[shown]):
            colour = tuple(int(c) for c in s.team_colour[team])
            for centre in (view.top(lay, x, y), view.side(lay, x, z)):
                _cross(draw, centre, r, colour)
        for x, y, z in s.collisions.pos[s.collisions.first <= f]:
            for cx, cy in (view.top(lay, x, y), view.side(lay, x, z)):
                draw.rectangle([cx - r, cy - r, cx + r, cy + r], outline=COLLISION, width=2)

    def _base_flashes(self, draw: ImageDraw.ImageDraw, f: int) -> None:
        s = self.scene
        hit = s.base_hits.team[(s.base_hits.first <= f) & (f < s.base_hits.last)]
        for team in np.unique(hit):
            cx, cy = self.view.top(self.layout, *s.team_base[team, :2])
            rad = self._base_px(team) + 4
            draw.ellipse([cx - rad, cy - rad, cx + rad, cy + rad], outline=BASE_FLASH, width=4)

    # -- once per replay --------------------------------------------------------------------------------

    def _base_px(self, team: int) -> float:
        # A 25 m base on a 2 km field is a few pixels; keep it visible at small output sizes.
        return max(3.0, float(self.scene.team_base_radius[team]) * self.view.scale)

    def _background(self) -> Image.Image:
        lay = self.layout
        image = Image.new("RGB", (lay.width, lay.height), BACKGROUND)
        draw = ImageDraw.Draw(image)
        for box in (lay.top, lay.side):
            draw.rectangle([box.x, box.y, box.x + box.w, box.y + box.h], fill=PANEL, outline=BORDER)
        self._grid(draw)
        self._bases(draw)
        self._legend(image, draw)
        # Titles go top right: the tick labels run down the left edge.
        for box, title in ((lay.top, "top view: x east, y north (m)"), (lay.side, "side view: x east, z up (m)")):
            draw.text((box.x + box.w - 4, box.y + 2), title, fill=MUTED, font=self.small, anchor="ra")
        return image

    def _grid(self, draw: ImageDraw.ImageDraw) -> None:
        s, lay, view = self.scene, self.layout, self.view
        top, side = lay.top, lay.side
        x_lo = view.centre_x - top.w / 2 / view.scale
        x_hi = view.centre_x + top.w / 2 / view.scale
        y_lo = view.centre_y - top.h / 2 / view.scale
        y_hi = view.centre_y + top.h / 2 / view.scale
        for x in nice_ticks(x_lo, x_hi):
            px, _ = view.top(lay, x, 0.0)
            draw.line([(px, top.y + 1), (px, top.y + top.h - 1)], fill=GRID)
            draw.line([(px, side.y + 1), (px, side.y + side.h - 1)], fill=GRID)
            draw.text((px + 2, top.y + top.h - lay.font_px - 2), f"{x:g}", fill=MUTED, font=self.small)
        for y in nice_ticks(y_lo, y_hi):
            _, py = view.top(lay, 0.0, y)
            draw.line([(top.x + 1, py), (top.x + top.w - 1, py)], fill=GRID)
            if py < top.y + top.h - 2.5 * self.small_px:  # leave the bottom row to the x labels
                draw.text((top.x + 2, py + 1), f"{y:g}", fill=MUTED, font=self.small)
        for z in nice_ticks(*s.z_range, target=3):
            _, pz = view.side(lay, 0.0, z)
            if z > s.z_range[0]:
                draw.line([(side.x + 1, pz), (side.x + side.w - 1, pz)], fill=GRID)
                draw.text((side.x + 2, pz - self.small_px - 1), f"{z:g}", fill=MUTED, font=self.small)
        _, ground = view.side(lay, 0.0, 0.0)
        draw.line([(side.x + 1, ground), (side.x + side.w - 1, ground)], fill=GROUND, width=2)

    def _bases(self, draw: ImageDraw.ImageDraw) -> None:
        s, lay, view = self.scene, self.layout, self.view
        for team, ((bx, by, bz), colour) in enumerate(zip(s.team_base, s.team_colour)):
            colour = tuple(int(c) for c in colour)
            tint = tuple(int(255 - (255 - c) * 0.2) for c in colour)
            rad = self._base_px(team)
            cx, cy = view.top(lay, bx, by)
            draw.ellipse([cx - rad, cy - rad, cx + rad, cy + rad], fill=tint, outline=colour, width=2)
            sx, sz = view.side(lay, bx, bz)
            rz = max(3.0, float(s.team_base_radius[team]) * view.z_scale)
            draw.arc([sx - rad, sz - rz, sx + rad, sz + rz], 180, 360, fill=colour, width=2)

    def _legend(self, image: Image.Image, draw: ImageDraw.ImageDraw) -> None:
        s, box, px = self.scene, self.layout.legend, self.layout.font_px
        draw.text((box.x, box.y), "altitude (m)", fill=TEXT, font=self.small)
        bar_x, bar_y, bar_w, bar_h = box.x, box.y + 1.6 * px, max(8, px * 0.8), box.h * 0.42
        # The bar, top = highest altitude, one row of pixels per colour.
        rows = int(bar_h)
        u = 1.0 - np.arange(rows) / max(rows - 1, 1)
        z = s.z_range[0] + u * (s.z_range[1] - s.z_range[0])
        strip = altitude_colours(z, s.z_range)[:, None, :].repeat(int(bar_w), axis=1)
        image.paste(Image.fromarray(strip, "RGB"), (int(bar_x), int(bar_y)))
        draw.rectangle([bar_x, bar_y, bar_x + int(bar_w), bar_y + rows], outline=BORDER)
        for tick in nice_ticks(*s.z_range, target=4):
            ty = bar_y + (1 - (tick - s.z_range[0]) / (s.z_range[1] - s.z_range[0])) * (rows - 1)
            draw.line([(bar_x + bar_w, ty), (bar_x + bar_w + 3, ty)], fill=MUTED)
            draw.text((bar_x + bar_w + 5, ty - px * 0.45), f"{tick:g}", fill=MUTED, font=self.small)
        y, r = bar_y + rows + px, self.radius + 1
        for label, draw_key in self._legend_keys(r):
            draw_key(draw, box.x + r, y + px * 0.45)
            draw.text((box.x + 3 * r, y), label, fill=TEXT, font=self.small)
            y += px * 1.3
        for team, (name, colour) in enumerate(zip(s.team_names, s.team_colour)):
            colour = tuple(int(c) for c in colour)
            draw.ellipse([box.x, y + 1, box.x + 2 * r, y + 1 + 2 * r], outline=colour, width=2)
            draw.text((box.x + 3 * r, y), name, fill=colour, font=self.small)
            y += px * 1.3
            groups = s.team_groups[team] if s.team_groups else ()
            for group in groups if len(groups) > 1 else ():  # one group is the team itself
                draw.text((box.x + 3 * r, y), f"- {group}", fill=MUTED, font=self.small)
                y += px * 1.3

    @staticmethod
    def _legend_keys(r: int):
        def line(colour, width):
            return lambda d, x, y: d.line([(x - r, y), (x + r, y)], fill=colour, width=width)

        def kill(d, x, y):  # a kill line ending in the victim's cross, grey here: on screen they are team colours
            d.line([(x - r, y), (x + 0.3 * r, y)], fill=MUTED, width=3)
            _cross(d, (x + 0.3 * r, y), 0.7 * r, MUTED)

        def square(d, x, y):
            d.rectangle([x - r, y - r, x + r, y + r], outline=COLLISION, width=2)

        def ring(d, x, y):
            d.ellipse([x - r, y - r, x + r, y + r], outline=BASE_FLASH, width=2)

        return [("hit", line(SHOT_HIT, 2)), ("miss", line(SHOT_MISS, 1)), ("kill", kill), ("collision", square),
                ("base hit", ring)]


def _cross(draw: ImageDraw.ImageDraw, centre, r: float, colour) -> None:
    """A kill marker: a × in `colour` over a black one twice as wide, so it reads on any background."""
    cx, cy = centre
    for fill, width in ((KILL, 4), (colour, 2)):
        draw.line([(cx - r, cy - r), (cx + r, cy + r)], fill=fill, width=width)
        draw.line([(cx - r, cy + r), (cx + r, cy - r)], fill=fill, width=width)
