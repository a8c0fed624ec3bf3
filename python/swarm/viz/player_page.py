"""The HTML replay player: one page, its script inline, the replay data inserted by swarm.viz.web.

Kept as a Python string rather than a package data file so that it ships with the module whatever the
packaging configuration. It needs nothing from the network, so a saved .html works offline.

URL options (for sharing a moment, and used by the tests): ?seek=N|end, follow=AGENT, zoom=Z, play=1.
The player's state is in window.swarmPlayer and, as JSON, in the hidden #state element.
"""

PAGE = r"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>__TITLE__</title>
<style>
  body { font: 13px sans-serif; margin: 8px; background: #f4f4f1; color: #191919; }
  #controls { display: flex; gap: 10px; align-items: center; margin-bottom: 6px; width: __WIDTH__px; }
  #scrub { flex: 1; }
  #play { width: 5em; }
  canvas { display: block; }
</style>
</head>
<body>
<div id="controls">
  <button id="play" type="button">Play</button>
  <input id="scrub" type="range" min="0" max="0" value="0" step="1" aria-label="frame">
  <label>speed <select id="speed">
    <option value="0.25">0.25x</option><option value="0.5">0.5x</option><option value="1" selected>1x</option>
    <option value="2">2x</option><option value="4">4x</option><option value="8">8x</option>
  </select></label>
  <label>follow <select id="follow"><option value="-1">none</option></select></label>
  <label>zoom <select id="zoom">
    <option value="1" selected>1x</option><option value="2">2x</option><option value="4">4x</option>
    <option value="8">8x</option><option value="16">16x</option>
  </select></label>
</div>
<canvas id="canvas" width="__WIDTH__" height="__HEIGHT__"></canvas>
<output id="state" hidden></output>
<script type="application/json" id="replay-data">__DATA__</script>
<script>
"use strict";
(() => {
  const D = JSON.parse(document.getElementById("replay-data").textContent);
  const $ = (id) => document.getElementById(id);
  const ui = { play: $("play"), scrub: $("scrub"), speed: $("speed"), follow: $("follow"), zoom: $("zoom"),
               state: $("state") };
  const canvas = $("canvas"), ctx = canvas.getContext("2d");
  const L = D.layout, C = D.colours, ext = D.extents;
  const nFrames = D.t.length, nAgents = D.team.length;
  const fitScale = Math.min(L.top[2] / (ext.x[1] - ext.x[0]), L.top[3] / (ext.y[1] - ext.y[0]));
  const zScale = L.side[3] / (ext.z[1] - ext.z[0]);
  const home = [(ext.x[0] + ext.x[1]) / 2, (ext.y[0] + ext.y[1]) / 2];
  const radius = Math.max(2, Math.round(D.fontPx * 0.35));
  const decimals = Math.min(3, Math.max(1, Math.ceil(-Math.log10(D.frameDt))));
  const rgb = (c) => `rgb(${c[0]},${c[1]},${c[2]})`;
  const font = (scale) => `${Math.round(D.fontPx * scale)}px sans-serif`;

  const player = { frame: 0, nFrames, drawnAgents: 0, playing: false, follow: -1, zoom: 1, centre: home,
                   seek, play, pause };
  window.swarmPlayer = player;

  // Positions are integer decimetres and yaw integer centiradians in the data, to keep the file small.
  const posOf = (f, i) => [D.pos[f][3 * i] / 10, D.pos[f][3 * i + 1] / 10, D.pos[f][3 * i + 2] / 10];
  const aliveAt = (f, i) => D.alive[f].charCodeAt(i) === 49;  // "1"
  const dm = (a, k) => [a[k] / 10, a[k + 1] / 10, a[k + 2] / 10];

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

  // The followed agent's position, or where it was last seen alive; otherwise the whole-field centre.
  function viewCentre(f) {
    if (player.follow < 0) return home;
    for (let g = f; g >= 0; g--) if (aliveAt(g, player.follow)) return posOf(g, player.follow).slice(0, 2);
    return home;
  }

  function makeView(f) {
    const c = viewCentre(f), s = fitScale * player.zoom;
    return {
      centre: c,
      top: (x, y) => [L.top[0] + L.top[2] / 2 + (x - c[0]) * s, L.top[1] + L.top[3] / 2 - (y - c[1]) * s],
      side: (x, z) => [L.side[0] + L.side[2] / 2 + (x - c[0]) * s,
                       L.side[1] + L.side[3] - (z - ext.z[0]) * zScale],
      xRange: [c[0] - L.top[2] / 2 / s, c[0] + L.top[2] / 2 / s],
      yRange: [c[1] - L.top[3] / 2 / s, c[1] + L.top[3] / 2 / s],
      scale: s,
    };
  }

  function line(a, b, colour, width) {
    ctx.strokeStyle = rgb(colour); ctx.lineWidth = width;
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
  }

  function cross(p, r) { line([p[0] - r, p[1] - r], [p[0] + r, p[1] + r], C.kill, 2);
                         line([p[0] - r, p[1] + r], [p[0] + r, p[1] - r], C.kill, 2); }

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

  function drawTop(f, v) {
    const top = L.top;
    for (const x of niceTicks(v.xRange[0], v.xRange[1], 5)) {
      const px = v.top(x, 0)[0];
      line([px, top[1]], [px, top[1] + top[3]], C.grid, 1);
      text(String(x), px + 2, top[1] + top[3] - D.fontPx - 2, C.muted, 0.8);
    }
    for (const y of niceTicks(v.yRange[0], v.yRange[1], 5)) {
      const py = v.top(0, y)[1];
      line([top[0], py], [top[0] + top[2], py], C.grid, 1);
      // The bottom row is left to the x labels.
      if (py < top[1] + top[3] - 2 * D.fontPx) text(String(y), top[0] + 2, py + 1, C.muted, 0.8);
    }
    D.teams.forEach((team, k) => {
      const c = v.top(team.base[0], team.base[1]), r = Math.max(3, team.radius * v.scale);
      ctx.beginPath(); ctx.arc(c[0], c[1], r, 0, 2 * Math.PI);
      ctx.fillStyle = rgb(team.colour.map((ch) => Math.round(255 - (255 - ch) * 0.2))); ctx.fill();
      ctx.strokeStyle = rgb(team.colour); ctx.lineWidth = 2; ctx.stroke();
      if (D.baseHits.some((h) => h[2] === k && h[0] <= f && f < h[1])) {
        ctx.beginPath(); ctx.arc(c[0], c[1], r + 4, 0, 2 * Math.PI);
        ctx.strokeStyle = rgb(C.baseFlash); ctx.lineWidth = 4; ctx.stroke();
      }
    });
    drawEvents(f, (p) => v.top(p[0], p[1]));
    let drawn = 0;
    const live = [];
    for (let i = 0; i < nAgents; i++) if (aliveAt(f, i)) live.push([i, posOf(f, i)]);
    live.sort((a, b) => a[1][2] - b[1][2]);  // lowest first, so higher agents are on top
    for (const [i, p] of live) {
      const c = v.top(p[0], p[1]), yaw = D.yaw[f][i] / 100, team = D.teams[D.team[i]].colour;
      line(c, [c[0] + 2.6 * radius * Math.cos(yaw), c[1] - 2.6 * radius * Math.sin(yaw)], team, 2);
      ctx.beginPath(); ctx.arc(c[0], c[1], radius, 0, 2 * Math.PI);
      ctx.fillStyle = altitudeColour(p[2]); ctx.fill();
      ctx.strokeStyle = rgb(team); ctx.lineWidth = i === player.follow ? 3 : 2; ctx.stroke();
      drawn++;
    }
    title("top view (x-y)", top);
    return drawn;
  }

  function drawSide(f, v) {
    const side = L.side;
    for (const x of niceTicks(v.xRange[0], v.xRange[1], 5)) {
      const px = v.side(x, 0)[0];
      line([px, side[1]], [px, side[1] + side[3]], C.grid, 1);
    }
    for (const z of niceTicks(ext.z[0], ext.z[1], 3)) {
      if (z <= ext.z[0]) continue;
      const pz = v.side(0, z)[1];
      line([side[0], pz], [side[0] + side[2], pz], C.grid, 1);
      text(String(z), side[0] + 2, pz - D.fontPx * 0.8 - 1, C.muted, 0.8);
    }
    const ground = v.side(0, 0)[1];
    line([side[0], ground], [side[0] + side[2], ground], C.ground, 2);
    for (const team of D.teams) {
      const c = v.side(team.base[0], team.base[2]);
      ctx.beginPath();
      const rx = Math.max(3, team.radius * v.scale), rz = Math.max(3, team.radius * zScale);
      ctx.ellipse(c[0], c[1], rx, rz, 0, Math.PI, 2 * Math.PI);
      ctx.strokeStyle = rgb(team.colour); ctx.lineWidth = 2; ctx.stroke();
    }
    drawEvents(f, (p) => v.side(p[0], p[2]));
    for (let i = 0; i < nAgents; i++) {
      if (!aliveAt(f, i)) continue;
      const p = posOf(f, i), c = v.side(p[0], p[2]);
      ctx.beginPath(); ctx.arc(c[0], c[1], radius - 1, 0, 2 * Math.PI);
      ctx.fillStyle = rgb(D.teams[D.team[i]].colour); ctx.fill();
    }
    title("side view (x-z)", side);
  }

  // Kills, collisions and shots in one view; `project` maps a world point to that view's pixels.
  function drawEvents(f, project) {
    for (const k of D.kills) if (k[0] <= f) cross(project(dm(k, 1)), radius + 1);
    for (const k of D.collisions) if (k[0] <= f) square(project(dm(k, 1)), radius + 1);
    const shown = D.shots.filter((s) => s[0] <= f && f < s[1]).sort((a, b) => a[2] - b[2]);  // hits on top
    for (const s of shown) {
      line(project(dm(s, 3)), project(dm(s, 6)), s[2] ? C.shotHit : C.shotMiss, s[2] ? 2 : 1);
    }
  }

  function drawHeader(f) {
    const h = L.header, y = h[1] + (h[3] - D.fontPx) / 2;
    let x = h[0];
    x += text(`${D.mission}   t = ${D.t[f].toFixed(decimals)} s   frame ${f + 1}/${nFrames}   `, x, y, C.text, 1);
    D.teams.forEach((team, k) => {
      let alive = 0, total = 0;
      for (let i = 0; i < nAgents; i++) if (D.team[i] === k) { total++; if (aliveAt(f, i)) alive++; }
      x += text(`${team.name} ${alive}/${total}   `, x, y, team.colour, 1);
    });
  }

  function drawLegend() {
    const g = L.legend, px = D.fontPx, barW = Math.max(8, px * 0.8), barH = Math.floor(g[3] * 0.42);
    const barY = g[1] + 1.6 * px;
    text("altitude (m)", g[0], g[1], C.text, 0.8);
    for (let row = 0; row < barH; row++) {
      const z = ext.z[0] + (1 - row / Math.max(barH - 1, 1)) * (ext.z[1] - ext.z[0]);
      ctx.fillStyle = altitudeColour(z); ctx.fillRect(g[0], barY + row, barW, 1);
    }
    ctx.strokeStyle = rgb(C.border); ctx.lineWidth = 1; ctx.strokeRect(g[0], barY, barW, barH);
    for (const z of niceTicks(ext.z[0], ext.z[1], 4)) {
      const ty = barY + (1 - (z - ext.z[0]) / (ext.z[1] - ext.z[0])) * (barH - 1);
      text(String(z), g[0] + barW + 5, ty - px * 0.45, C.muted, 0.8);
    }
    const r = radius + 1;
    let y = barY + barH + px;
    const keys = [["hit", (p) => line([p[0] - r, p[1]], [p[0] + r, p[1]], C.shotHit, 2)],
                  ["miss", (p) => line([p[0] - r, p[1]], [p[0] + r, p[1]], C.shotMiss, 1)],
                  ["kill", (p) => cross(p, r)], ["collision", (p) => square(p, r)]];
    for (const [label, key] of keys) {
      key([g[0] + r, y + px * 0.45]); text(label, g[0] + 3 * r, y, C.text, 0.8); y += px * 1.3;
    }
    for (const team of D.teams) {
      ctx.beginPath(); ctx.arc(g[0] + r, y + r, r, 0, 2 * Math.PI);
      ctx.strokeStyle = rgb(team.colour); ctx.lineWidth = 2; ctx.stroke();
      text(team.name, g[0] + 3 * r, y, team.colour, 0.8); y += px * 1.3;
    }
  }

  function draw() {
    const f = player.frame, v = makeView(f);
    ctx.fillStyle = rgb(C.background); ctx.fillRect(0, 0, canvas.width, canvas.height);
    let drawn = 0;
    inPanel(L.top, () => { drawn = drawTop(f, v); });
    inPanel(L.side, () => drawSide(f, v));
    drawHeader(f);
    drawLegend();
    player.drawnAgents = drawn;
    player.centre = v.centre;
    ui.scrub.value = String(f);
    const box = canvas.getBoundingClientRect();  // where the drawing is on the page, for screenshots
    ui.state.textContent = JSON.stringify({ frame: f, nFrames, drawnAgents: drawn, t: D.t[f],
                                            follow: player.follow, zoom: player.zoom, centre: v.centre,
                                            canvas: [box.left, box.top, box.width, box.height] });
  }

  function seek(i) {
    player.frame = Math.max(0, Math.min(nFrames - 1, Math.round(Number(i) || 0)));
    draw();
  }

  // Playback advances by replay time: D.fps frames per second at 1x, carrying fractions between ticks.
  // Ticks are timers rather than requestAnimationFrame so that playback also runs in headless browsers.
  let lastTime = 0, carried = 0, timer = null;
  function tick() {
    const now = performance.now(), rate = D.fps * Number(ui.speed.value);
    carried += (now - lastTime) / 1000 * rate;
    lastTime = now;
    const step = Math.floor(carried);
    carried -= step;
    if (step > 0) seek(player.frame + step);
    if (player.frame >= nFrames - 1) { pause(); return; }
    timer = setTimeout(tick, Math.max(10, 1000 / rate));
  }

  function play() {
    if (player.frame >= nFrames - 1) seek(0);
    clearTimeout(timer);
    player.playing = true; ui.play.textContent = "Pause"; lastTime = performance.now(); carried = 0;
    timer = setTimeout(tick, 0);
  }

  function pause() { clearTimeout(timer); player.playing = false; ui.play.textContent = "Play"; }

  function setFollow(i) {
    player.follow = Number.isInteger(i) && i >= 0 && i < nAgents ? i : -1;
    ui.follow.value = String(player.follow);
  }

  function setZoom(z) {
    player.zoom = z > 0 ? z : 1;
    const listed = [...ui.zoom.options].some((o) => Number(o.value) === player.zoom);
    if (!listed) ui.zoom.add(new Option(`${player.zoom}x`, player.zoom));  // e.g. ?zoom=3
    ui.zoom.value = String(player.zoom);
  }

  D.team.forEach((k, i) => ui.follow.add(new Option(`${i}: ${D.teams[k].name} ${D.kind[i]}`, String(i))));
  ui.scrub.max = String(nFrames - 1);
  ui.play.addEventListener("click", () => (player.playing ? pause() : play()));
  ui.scrub.addEventListener("input", () => { pause(); seek(ui.scrub.value); });
  ui.follow.addEventListener("change", () => { setFollow(Number(ui.follow.value)); draw(); });
  ui.zoom.addEventListener("change", () => { setZoom(Number(ui.zoom.value)); draw(); });
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); player.playing ? pause() : play(); }
    if (e.key === "ArrowRight") { pause(); seek(player.frame + 1); }
    if (e.key === "ArrowLeft") { pause(); seek(player.frame - 1); }
  });

  const query = new URLSearchParams(location.search);
  if (query.has("follow")) setFollow(Number(query.get("follow")));
  if (query.has("zoom")) setZoom(Number(query.get("zoom")));
  seek(query.get("seek") === "end" ? nFrames - 1 : query.get("seek"));
  if (query.get("play") === "1") play();
})();
</script>
</body>
</html>
"""
