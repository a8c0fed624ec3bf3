"""The HTML replay player: one page, its script inline, the replay data inserted by swarm_evolve.viz.web.

Kept as Python strings rather than package data files so that it ships with the module whatever the
packaging configuration. It needs nothing from the network, so a saved .html works offline. The script is
one function in four parts: this file's core (data, where the views look, drawing helpers),
swarm_evolve.viz.player_flat (the top and side views, header and legend), swarm_evolve.viz.player_3d (the perspective and
chase views) and swarm_evolve.viz.player_controls (controls, mouse, playback, URL options).

URL options (for sharing a moment, and used by the tests): ?seek=N|end, follow=AGENT, zoom=Z, centre=X,Y,
fit=0|1, view=2d|3d|chase, azimuth=DEG, elevation=DEG, play=1. The player's state is in window.swarmPlayer
and, as JSON, in the hidden #state element.
"""

from swarm_evolve.viz.player_3d import SCRIPT as SCRIPT_3D
from swarm_evolve.viz.player_controls import SCRIPT as SCRIPT_CONTROLS
from swarm_evolve.viz.player_flat import SCRIPT as SCRIPT_FLAT

HTML = r"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>__TITLE__</title>
<style>
  html, body { height: 100%; }
  body { font: 13px sans-serif; margin: 0; padding: 8px; box-sizing: border-box; background: #f4f4f1;
         color: #191919; }
  body.fills { overflow: hidden; }
  #controls { display: flex; flex-wrap: wrap; gap: 4px 10px; align-items: center; margin-bottom: 6px; }
  #scrub { flex: 1; min-width: 120px; }
  #play { width: 5em; }
  #zoom { display: inline-block; min-width: 3.5em; text-align: center; }
  canvas { display: block; cursor: grab; touch-action: none; }
</style>
</head>
<body>
<div id="controls" style="width: __WIDTH__px">
  <button id="play" type="button">Play</button>
  <input id="scrub" type="range" min="0" max="0" value="0" step="1" aria-label="frame">
  <label>speed <select id="speed">
    <option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option>
    <option value="2">2x</option><option value="4">4x</option><option value="8">8x</option>
  </select></label>
  <label>view <select id="view">
    <option value="2d" selected>top + side</option><option value="3d">3-D</option><option value="chase">chase</option>
  </select></label>
  <label>follow <select id="follow"><option value="-1">none</option></select></label>
  <span>zoom <button id="zoomOut" type="button" aria-label="zoom out">&minus;</button><output id="zoom">1x</output><button id="zoomIn" type="button" aria-label="zoom in">+</button></span>
  <label title="keep every live agent in view"><input id="fit" type="checkbox"> fit</label>
</div>
<canvas id="canvas" width="__WIDTH__" height="__HEIGHT__" style="width: __WIDTH__px; height: __HEIGHT__px"></canvas>
<output id="state" hidden></output>
<script type="application/json" id="replay-data">__DATA__</script>
<script>
"use strict";
(async () => {
__CORE__
__FLAT__
__3D__
__CONTROLS__
})();
</script>
</body>
</html>
"""

CORE = r"""
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const $ = (id) => document.getElementById(id);
  const ui = { controls: $("controls"), play: $("play"), scrub: $("scrub"), speed: $("speed"), view: $("view"), follow: $("follow"),
               zoomIn: $("zoomIn"), zoomOut: $("zoomOut"), zoom: $("zoom"), fit: $("fit"), state: $("state") };
  const canvas = $("canvas"), ctx = canvas.getContext("2d");
  const C = D.colours, ext = D.extents;

  // Tracks are base64 of deflated little-endian binary arrays (the byte order of every browser's
  // TypedArrays); a track with a "row" holds each frame as its difference from the frame before.
  const ARRAYS = { Uint8Array, Uint16Array, Int16Array, Int32Array, Float64Array };
  async function decode(track) {
    const text = atob(track.data), packed = new Uint8Array(text.length);
    for (let k = 0; k < text.length; k++) packed[k] = text.charCodeAt(k);
    const stream = new Blob([packed]).stream().pipeThrough(new DecompressionStream("deflate"));
    const array = new ARRAYS[track.type](await new Response(stream).arrayBuffer());
    if (track.row) for (let k = track.row; k < array.length; k++) array[k] += array[k - track.row];  // wraps like the encoder
    return array;
  }
  if (typeof DecompressionStream === "undefined") {
    ctx.font = "16px sans-serif";
    ctx.fillText("This browser cannot unpack the replay: it needs DecompressionStream", 10, 30);
    ctx.fillText("(Chrome or Edge 80+, Firefox 113+, Safari 16.4+).", 10, 54);
    return;
  }
  const TR = D.tracks;
  const [POS, YAW, ALIVE, T, TALLY] = await Promise.all([TR.pos, TR.yaw, TR.alive, TR.t, D.tally].map(decode));
  const Q0 = TR.pos.origin, QS = TR.pos.step;
  const SCORE = D.score ? await decode(D.score) : null;
  const nFrames = T.length, nAgents = D.team.length, nTeams = D.teams.length;
  const posOf = (f, i) => {
    const k = 3 * (f * nAgents + i);
    return [Q0[0] + POS[k] * QS[0], Q0[1] + POS[k + 1] * QS[1], Q0[2] + POS[k + 2] * QS[2]];
  };
  const yawOf = (f, i) => YAW[f * nAgents + i] * TR.yaw.scale;
  const aliveAt = (f, i) => { const b = f * nAgents + i; return ((ALIVE[b >> 3] >> (b & 7)) & 1) === 1; };
  const dm = (a, k) => [a[k] / 10, a[k + 1] / 10, a[k + 2] / 10];  // event positions are decimetres

  // Above this many agents the page opens fitted to the live agents rather than to the whole field.
  const FIT_ABOVE = 200;
  const MIN_ZOOM = 0.25, MAX_ZOOM = 4096, MIN_FIT_M = 50, FIT_MARGIN = 1.15;
  const home = [(ext.x[0] + ext.x[1]) / 2, (ext.y[0] + ext.y[1]) / 2];
  const decimals = Math.min(3, Math.max(1, Math.ceil(-Math.log10(D.frameDt))));
  const rgb = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;
  const font = (scale) => `${Math.round(fontPx * scale)}px sans-serif`;

  // Python's make_layout (scene.py) in JavaScript, as [x, y, w, h] rectangles; a test keeps them equal.
  const half = (x) => Math.floor(x + 0.5);
  function makeLayout(width, height) {
    const fontPx = Math.max(9, half(height / 42)), pad = Math.max(4, half(width / 160));
    const lines = 1 + Math.ceil(Math.max(nTeams, 1) / D.teamsPerHeaderLine);
    const headerH = half(fontPx * (0.4 + 1.4 * lines)), legendW = Math.max(56, half(width * 0.11));
    const bodyH = height - headerH - 3 * pad, topH = half(bodyH * 0.72), panelW = width - legendW - 3 * pad;
    return { fontPx, header: [pad, 0, width - 2 * pad, headerH], top: [pad, headerH + pad, panelW, topH],
             side: [pad, headerH + 2 * pad + topH, panelW, bodyH - topH],
             legend: [2 * pad + panelW, headerH + pad, legendW, bodyH + pad] };
  }

  // The canvas fills the window below the controls (at least D.minSize), unless the page was written with a
  // fixed size (D.size). It is drawn at the screen's pixel density, in CSS pixels.
  let L, fontPx, fitScale, zScale, radius, cssSize;
  function resize() {
    let [w, h] = D.size || [0, 0], fills = false;
    if (!D.size) {
      const page = document.documentElement, pad = 8;
      w = Math.max(D.minSize[0], page.clientWidth - 2 * pad);
      ui.controls.style.width = `${w}px`;
      h = Math.max(D.minSize[1], page.clientHeight - canvas.offsetTop - pad);
      // No scroll bars while the canvas fits (one would narrow the window it is fitted to); a window
      // smaller than the smallest canvas scrolls.
      fills = w === page.clientWidth - 2 * pad && h === page.clientHeight - canvas.offsetTop - pad;
    }
    document.body.classList.toggle("fills", fills);
    const ratio = window.devicePixelRatio || 1;
    canvas.width = Math.round(w * ratio); canvas.height = Math.round(h * ratio);
    canvas.style.width = `${w}px`; canvas.style.height = `${h}px`;
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    cssSize = [w, h];
    L = makeLayout(w, h);
    fontPx = L.fontPx;
    fitScale = Math.min(L.top[2] / (ext.x[1] - ext.x[0]), L.top[3] / (ext.y[1] - ext.y[0]));
    zScale = L.side[3] / (ext.z[1] - ext.z[0]);
    radius = Math.max(2, half(fontPx * 0.35));
  }
  resize();
  const clampZoom = (z) => Math.min(MAX_ZOOM, Math.max(MIN_ZOOM, z));

  const player = { frame: 0, nFrames, drawnAgents: 0, playing: false, follow: -1, zoom: 1, centre: home,
                   fit: nAgents > FIT_ABOVE, view: "2d", azimuth: -60, elevation: 35, ready: false,
                   seek, play, pause, positionOf: posOf, aliveAt, yawOf, makeLayout };
  window.swarmPlayer = player;
  let pan = home.slice();  // the view centre when nothing is followed and fit is off

  function altitudeColour(z) {
    const u = Math.min(1, Math.max(0, (z - ext.z[0]) / (ext.z[1] - ext.z[0]))) * (D.colormap.length - 1);
    const k = Math.min(D.colormap.length - 2, Math.floor(u)), w = u - k;
    const a = D.colormap[k], b = D.colormap[k + 1];
    return rgb([0, 1, 2].map((c) => Math.round(a[c] + (b[c] - a[c]) * w)));
  }

  function niceTicks(lo, hi, target) {
    const raw = (hi - lo) / target, power = Math.pow(10, Math.floor(Math.log10(raw)));
    const step = [1, 2, 5, 10].map((m) => m * power).find((s) => s >= raw);
    const ticks = [];
    for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) ticks.push(+v.toPrecision(12));
    return ticks;
  }

  function liveAgents(f) {
    const live = [];
    for (let i = 0; i < nAgents; i++) if (aliveAt(f, i)) live.push(i);
    return live;
  }

  // The followed agent's position, or where it was last seen alive.
  function followedPosition(f) {
    for (let g = f; g >= 0; g--) if (aliveAt(g, player.follow)) return posOf(g, player.follow);
    return null;
  }

  // The box around the live agents at frame f, and the zoom that puts it in the top view with a margin.
  function fitted(f) {
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (const i of liveAgents(f)) {
      const p = posOf(f, i);
      for (let a = 0; a < 3; a++) { lo[a] = Math.min(lo[a], p[a]); hi[a] = Math.max(hi[a], p[a]); }
    }
    if (lo[0] > hi[0]) return { centre: home, zoom: 1, middle: [home[0], home[1], (ext.z[0] + ext.z[1]) / 2] };
    const w = Math.max(hi[0] - lo[0], MIN_FIT_M), h = Math.max(hi[1] - lo[1], MIN_FIT_M);
    const middle = [0, 1, 2].map((a) => (lo[a] + hi[a]) / 2);
    return { centre: middle.slice(0, 2), middle,
             zoom: clampZoom(Math.min(L.top[2] / w, L.top[3] / h) / FIT_MARGIN / fitScale) };
  }

  // Where the views look at frame f: fit sets the zoom (and the centre), a followed agent the centre.
  function lookAt(f) {
    let centre = pan, middle = [pan[0], pan[1], (ext.z[0] + ext.z[1]) / 2];
    if (player.fit) {
      const box = fitted(f);
      setZoom(box.zoom);
      pan = centre = box.centre;
      middle = box.middle;
    }
    if (player.follow >= 0) {
      const p = followedPosition(f);
      if (p) { centre = p.slice(0, 2); middle = p; }
    }
    return { centre, middle };
  }

  function line(a, b, colour, width) {
    ctx.strokeStyle = rgb(colour); ctx.lineWidth = width;
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
  }

  // A kill marker: a cross in the victim team's colour over a black one twice as wide.
  function cross(p, r, colour) {
    for (const [c, w] of [[C.kill, 4], [colour, 2]]) {
      line([p[0] - r, p[1] - r], [p[0] + r, p[1] + r], c, w);
      line([p[0] - r, p[1] + r], [p[0] + r, p[1] - r], c, w);
    }
  }

  function square(p, r) { ctx.strokeStyle = rgb(C.collision); ctx.lineWidth = 2;
                          ctx.strokeRect(p[0] - r, p[1] - r, 2 * r, 2 * r); }

  function text(s, x, y, colour, scale) {
    ctx.fillStyle = rgb(colour); ctx.font = font(scale); ctx.textBaseline = "top"; ctx.fillText(s, x, y);
    return ctx.measureText(s).width;
  }

  // Panel titles go top right: the tick labels run down the left edge.
  function title(s, rect) {
    ctx.font = font(0.8);
    text(s, rect[0] + rect[2] - 4 - ctx.measureText(s).width, rect[1] + 2, C.muted, 0.8);
  }

  function inPanel(rect, drawInside) {
    ctx.fillStyle = rgb(C.panel); ctx.fillRect(rect[0], rect[1], rect[2], rect[3]);
    ctx.save(); ctx.beginPath(); ctx.rect(rect[0], rect[1], rect[2], rect[3]); ctx.clip();
    drawInside();
    ctx.restore();
    ctx.strokeStyle = rgb(C.border); ctx.lineWidth = 1; ctx.strokeRect(rect[0], rect[1], rect[2], rect[3]);
  }

  // Kill lines shown at frame f, as [kill, shooter end, victim end]: the shooter end follows the shooter
  // while it lives, so the line ends on its glyph.
  function killLines(f) {
    const shown = [];
    for (const k of D.kills) {
      if (k[0] > f || f >= k[1]) continue;
      shown.push([k, aliveAt(f, k[2]) ? posOf(f, k[2]) : dm(k, 8), dm(k, 5)]);
    }
    return shown;
  }

  // Glyphs shrink where agents crowd: 0.4 of the median pixel distance to the nearest other agent, between
  // 1.5 px and the full radius. At most 256 agents are measured (against all), so large swarms stay fast.
  function glyphRadius(points) {
    if (points.length < 2) return radius;
    const stride = Math.ceil(points.length / 256), nearest = [];
    for (let a = 0; a < points.length; a += stride) {
      let best = Infinity;
      for (let b = 0; b < points.length; b++) {
        if (b === a) continue;
        const dx = points[a][0] - points[b][0], dy = points[a][1] - points[b][1];
        best = Math.min(best, dx * dx + dy * dy);
      }
      nearest.push(Math.sqrt(best));
    }
    nearest.sort((p, q) => p - q);
    return Math.min(radius, Math.max(1.5, 0.4 * nearest[nearest.length >> 1]));
  }

  // One agent glyph: altitude fill, team outline and a heading tick; below 3 px the fill is the team colour,
  // since an altitude colour that small only hides which side the agent is on.
  function glyph(c, r, yaw, i, z) {
    const team = D.teams[D.team[i]].colour;
    if (yaw !== null) line(c, [c[0] + 2.6 * r * Math.cos(yaw), c[1] - 2.6 * r * Math.sin(yaw)], team, r < 3 ? 1 : 2);
    ctx.beginPath(); ctx.arc(c[0], c[1], r, 0, 2 * Math.PI);
    ctx.fillStyle = r < 3 ? rgb(team) : altitudeColour(z); ctx.fill();
    if (r >= 3 || i === player.follow) {
      ctx.strokeStyle = rgb(i === player.follow ? C.text : team); ctx.lineWidth = i === player.follow ? 3 : 2;
      ctx.stroke();
    }
  }
"""


def page_template() -> str:
    """The page with __TITLE__, __WIDTH__, __HEIGHT__ and __DATA__ left for swarm_evolve.viz.web to fill."""
    return (HTML.replace("__CORE__", CORE).replace("__FLAT__", SCRIPT_FLAT).replace("__3D__", SCRIPT_3D)
            .replace("__CONTROLS__", SCRIPT_CONTROLS))
