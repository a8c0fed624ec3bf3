"""The HTML player's flat drawing: the top and side views, the header and the legend (JavaScript).

Part of the player script of swarm_evolve.viz.player_page: it uses that file's core (ctx, D, posOf, glyph, ...).
"""

SCRIPT = r"""
  function makeView(centre) {
    const c = centre, s = fitScale * player.zoom;
    return {
      top: (x, y) => [L.top[0] + L.top[2] / 2 + (x - c[0]) * s, L.top[1] + L.top[3] / 2 - (y - c[1]) * s],
      side: (x, z) => [L.side[0] + L.side[2] / 2 + (x - c[0]) * s,
                       L.side[1] + L.side[3] - (z - ext.z[0]) * zScale],
      xRange: [c[0] - L.top[2] / 2 / s, c[0] + L.top[2] / 2 / s],
      yRange: [c[1] - L.top[3] / 2 / s, c[1] + L.top[3] / 2 / s],
      scale: s,
    };
  }

  // The two views of frame f; returns what the state reports about the drawing.
  function drawFlat(f, look) {
    const v = makeView(look.centre), top = L.top;
    const live = liveAgents(f).map((i) => [i, posOf(f, i)]);
    live.sort((a, b) => a[1][2] - b[1][2]);  // lowest first, so higher agents are on top
    const points = live.map(([, p]) => v.top(p[0], p[1]));
    const inside = points.filter((c) => c[0] >= top[0] && c[0] <= top[0] + top[2] && c[1] >= top[1]
                                        && c[1] <= top[1] + top[3]);
    const r = glyphRadius(inside);
    let lines = 0;
    inPanel(L.top, () => { lines = drawTop(f, v, live, points, r); });
    inPanel(L.side, () => drawSide(f, v, live, r));
    return { drawnAgents: live.length, visibleAgents: inside.length, glyphRadius: r, killLines: lines,
             camera: null };
  }

  function drawTop(f, v, live, points, r) {
    const top = L.top;
    for (const x of niceTicks(v.xRange[0], v.xRange[1], 5)) {
      const px = v.top(x, 0)[0];
      line([px, top[1]], [px, top[1] + top[3]], C.grid, 1);
      text(String(x), px + 2, top[1] + top[3] - fontPx - 2, C.muted, 0.8);
    }
    for (const y of niceTicks(v.yRange[0], v.yRange[1], 5)) {
      const py = v.top(0, y)[1];
      line([top[0], py], [top[0] + top[2], py], C.grid, 1);
      // The bottom row is left to the x labels.
      if (py < top[1] + top[3] - 2 * fontPx) text(String(y), top[0] + 2, py + 1, C.muted, 0.8);
    }
    D.teams.forEach((team, k) => {
      const c = v.top(team.base[0], team.base[1]), rb = Math.max(3, team.radius * v.scale);
      ctx.beginPath(); ctx.arc(c[0], c[1], rb, 0, 2 * Math.PI);
      ctx.fillStyle = rgb(team.colour.map((ch) => Math.round(255 - (255 - ch) * 0.2))); ctx.fill();
      ctx.strokeStyle = rgb(team.colour); ctx.lineWidth = 2; ctx.stroke();
      if (D.baseHits.some((h) => h[2] === k && h[0] <= f && f < h[1])) {
        ctx.beginPath(); ctx.arc(c[0], c[1], rb + 4, 0, 2 * Math.PI);
        ctx.strokeStyle = rgb(C.baseFlash); ctx.lineWidth = 4; ctx.stroke();
      }
    });
    const lines = drawEvents(f, (p) => v.top(p[0], p[1]));
    live.forEach(([i, p], n) => glyph(points[n], r, yawOf(f, i), i, p[2]));
    title("top view: x east, y north (m)", top);
    return lines;
  }

  function drawSide(f, v, live, r) {
    const side = L.side;
    for (const x of niceTicks(v.xRange[0], v.xRange[1], 5)) {
      const px = v.side(x, 0)[0];
      line([px, side[1]], [px, side[1] + side[3]], C.grid, 1);
    }
    for (const z of niceTicks(ext.z[0], ext.z[1], 3)) {
      if (z <= ext.z[0]) continue;
      const pz = v.side(0, z)[1];
      line([side[0], pz], [side[0] + side[2], pz], C.grid, 1);
      text(String(z), side[0] + 2, pz - fontPx * 0.8 - 1, C.muted, 0.8);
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
    for (const [i, p] of live) {
      const c = v.side(p[0], p[2]);
      ctx.beginPath(); ctx.arc(c[0], c[1], Math.max(1, r - 1), 0, 2 * Math.PI);
      ctx.fillStyle = rgb(D.teams[D.team[i]].colour); ctx.fill();
    }
    title("side view: x east, z up (m)", side);
  }

  // Kills, collisions, kill lines and shots in one view; `project` maps a world point to that view's pixels
  // (or null where it cannot be drawn). Returns the number of kill lines drawn.
  function drawEvents(f, project) {
    const mark = (p, drawMark) => { const c = project(p); if (c) drawMark(c); };
    for (const k of D.kills) if (k[0] <= f) mark(dm(k, 5), (c) => cross(c, radius + 1, D.teams[k[4]].colour));
    for (const k of D.collisions) if (k[0] <= f) mark(dm(k, 1), (c) => square(c, radius + 1));
    let lines = 0;
    for (const [k, a, b] of killLines(f)) {  // under the shots: the killing hit lies on the same segment
      const pa = project(a), pb = project(b);
      if (pa && pb) { line(pa, pb, D.teams[k[3]].colour, 3); lines++; }
    }
    const shown = D.shots.filter((s) => s[0] <= f && f < s[1]).sort((a, b) => a[2] - b[2]);  // hits on top
    for (const s of shown) {
      const pa = project(dm(s, 3)), pb = project(dm(s, 6));
      if (pa && pb) line(pa, pb, s[2] ? C.shotHit : C.shotMiss, s[2] ? 2 : 1);
    }
    return lines;
  }

  // A team's entry in the header, as Scene.team_label (scene.py) writes it for the GIF.
  function teamLabel(f, k) {
    let alive = 0, total = 0;
    for (let i = 0; i < nAgents; i++) if (D.team[i] === k) { total++; if (aliveAt(f, i)) alive++; }
    const kills = TALLY[2 * (f * nTeams + k)], hits = TALLY[2 * (f * nTeams + k) + 1];
    let label = `${D.teams[k].name} ${alive}/${total}`;
    if (SCORE) {
      const last = f === nFrames - 1, value = last ? D.finalScore[k] : SCORE[f * nTeams + k];
      label += `  ${last ? "final score" : "score"} ${value.toFixed(3)}`;
    }
    return `${label}  (${kills} kills, ${hits} base hits)`;
  }

  // The mission and clock on the first line, then each team's entry, two to a line; returns the lines' text.
  function drawHeader(f) {
    const h = L.header, final = f === nFrames - 1 ? "   final result" : "";
    const first = `${D.mission}   t = ${T[f].toFixed(decimals)} s   frame ${f + 1}/${nFrames}${final}`;
    text(first, h[0], h[1] + 0.4 * fontPx, C.text, 1);
    const labels = D.teams.map((team, k) => {
      const line = Math.floor(k / D.teamsPerHeaderLine), column = k % D.teamsPerHeaderLine, label = teamLabel(f, k);
      text(label, h[0] + column * h[2] / D.teamsPerHeaderLine, h[1] + (0.4 + 1.4 * (line + 1)) * fontPx, team.colour, 1);
      return label;
    });
    return [first, ...labels];
  }

  function drawLegend() {
    const g = L.legend, px = fontPx, barW = Math.max(8, px * 0.8), barH = Math.floor(g[3] * 0.42);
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
    // The kill key is grey: on screen the line has the shooter's team colour and the cross the victim's.
    const keys = [["hit", (p) => line([p[0] - r, p[1]], [p[0] + r, p[1]], C.shotHit, 2)],
                  ["miss", (p) => line([p[0] - r, p[1]], [p[0] + r, p[1]], C.shotMiss, 1)],
                  ["kill", (p) => { line([p[0] - r, p[1]], [p[0] + 0.3 * r, p[1]], C.muted, 3);
                                    cross([p[0] + 0.3 * r, p[1]], 0.7 * r, C.muted); }],
                  ["collision", (p) => square(p, r)],
                  ["base hit", (p) => { ctx.beginPath(); ctx.arc(p[0], p[1], r, 0, 2 * Math.PI);
                                        ctx.strokeStyle = rgb(C.baseFlash); ctx.lineWidth = 2; ctx.stroke(); }]];
    for (const [label, key] of keys) {
      key([g[0] + r, y + px * 0.45]); text(label, g[0] + 3 * r, y, C.text, 0.8); y += px * 1.3;
    }
    for (const team of D.teams) {
      ctx.beginPath(); ctx.arc(g[0] + r, y + r, r, 0, 2 * Math.PI);
      ctx.strokeStyle = rgb(team.colour); ctx.lineWidth = 2; ctx.stroke();
      text(team.name, g[0] + 3 * r, y, team.colour, 0.8); y += px * 1.3;
      for (const group of team.groups) { text(`- ${group}`, g[0] + 3 * r, y, C.muted, 0.8); y += px * 1.3; }
    }
  }
"""
