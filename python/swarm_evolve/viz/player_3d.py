"""The HTML player's perspective views (JavaScript): a 3-D view the user turns by dragging, and a chase
view from behind the followed agent, both drawn on the one panel the top and side views share.

Part of the player script of swarm_evolve.viz.player_page: it uses that file's core (ctx, D, posOf, glyph, ...).
"""

SCRIPT = r"""
  const FOV_DEG = 50, DEG = Math.PI / 180;
  const fieldSize = Math.hypot(ext.x[1] - ext.x[0], ext.y[1] - ext.y[0]);
  // The 3-D view starts about a field's width away; the chase camera a twentieth of that behind its agent.
  const ORBIT_DISTANCE = 0.9 * fieldSize, CHASE_DISTANCE = Math.max(30, 0.05 * fieldSize);
  const panel3d = () => [L.top[0], L.top[1], L.top[2], L.side[1] + L.side[3] - L.top[1]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const unit = (a) => { const n = Math.hypot(a[0], a[1], a[2]); return [a[0] / n, a[1] / n, a[2] / n]; };

  // The followed agent's heading, at its last live frame for a dead one.
  function followedYaw(f) {
    for (let g = f; g >= 0; g--) if (aliveAt(g, player.follow)) return yawOf(g, player.follow);
    return 0;
  }

  // A camera looking at `target` from `distance` away, from the direction `azimuth` (degrees
  // counter-clockwise from +x, like yaw) and `elevation` (degrees above the ground), z up.
  function makeCamera(f, look) {
    const R = panel3d(), chase = player.view === "chase";
    const target = look.middle, azimuth = chase ? followedYaw(f) / DEG + 180 : player.azimuth;
    const distance = (chase ? CHASE_DISTANCE : ORBIT_DISTANCE) / player.zoom, el = player.elevation * DEG;
    const eye = [target[0] + distance * Math.cos(el) * Math.cos(azimuth * DEG),
                 target[1] + distance * Math.cos(el) * Math.sin(azimuth * DEG),
                 target[2] + distance * Math.sin(el)];
    const forward = unit(sub(target, eye)), right = unit([forward[1], -forward[0], 0]);
    const up = [right[1] * forward[2] - right[2] * forward[1], right[2] * forward[0] - right[0] * forward[2],
                right[0] * forward[1] - right[1] * forward[0]];
    const focal = R[3] / 2 / Math.tan(FOV_DEG / 2 * DEG), near = distance * 0.01;
    const cx = R[0] + R[2] / 2, cy = R[1] + R[3] / 2;
    const depth = (p) => dot(sub(p, eye), forward);
    const screen = (p, z) => { const d = sub(p, eye); return [cx + focal * dot(d, right) / z, cy - focal * dot(d, up) / z, z]; };
    // Screen pixels and depth of a world point, or null for a point behind the near plane.
    const project = (p) => { const z = depth(p); return z < near ? null : screen(p, z); };
    // A segment cut at the near plane, so a line reaching behind the camera still shows its visible part.
    const segment = (a, b, colour, width) => {
      const da = depth(a), db = depth(b);
      if (da < near && db < near) return;
      const cut = (p, q, dp, dq) => p.map((v, k) => v + (q[k] - v) * (near - dp) / (dq - dp));
      line(da < near ? screen(cut(a, b, da, db), near) : screen(a, da),
           db < near ? screen(cut(b, a, db, da), near) : screen(b, db), colour, width);
    };
    return { R, eye, target, azimuth: ((azimuth % 360) + 360) % 360, elevation: player.elevation, distance,
             focal, project, segment };
  }

  function drawGround(cam) {
    const z = 0, [x0, x1] = ext.x, [y0, y1] = ext.y;
    const xs = niceTicks(x0, x1, 6), ys = niceTicks(y0, y1, 6);
    for (const x of xs) cam.segment([x, y0, z], [x, y1, z], C.grid, 1);
    for (const y of ys) cam.segment([x0, y, z], [x1, y, z], C.grid, 1);
    const corners = [[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]];
    corners.forEach((c, k) => cam.segment(c, corners[(k + 1) % 4], C.ground, 2));
    const label = (s, p) => { const c = cam.project(p); if (c) text(s, c[0] + 2, c[1] + 2, C.muted, 0.8); };
    for (const x of xs) label(String(x), [x, y0, z]);
    for (const y of ys) label(String(y), [x0, y, z]);
    label("x east (m)", [x1 + 0.04 * (x1 - x0), y0, z]);
    label("y north (m)", [x0, y1 + 0.04 * (y1 - y0), z]);
  }

  function drawBases3d(f, cam) {
    D.teams.forEach((team, k) => {
      const ring = [];
      for (let a = 0; a <= 32; a++) {
        const th = a / 32 * 2 * Math.PI;
        ring.push([team.base[0] + team.radius * Math.cos(th), team.base[1] + team.radius * Math.sin(th), 0]);
      }
      const flash = D.baseHits.some((h) => h[2] === k && h[0] <= f && f < h[1]);
      for (let a = 0; a < 32; a++) {
        cam.segment(ring[a], ring[a + 1], flash ? C.baseFlash : team.colour, flash ? 4 : 2);
      }
    });
  }

  function draw3d(f, look) {
    const cam = makeCamera(f, look), R = cam.R;
    const agents = [];
    for (const i of liveAgents(f)) {
      const p = posOf(f, i), c = cam.project(p);
      if (c) agents.push([i, p, c]);
    }
    agents.sort((a, b) => b[2][2] - a[2][2]);  // farthest first, so nearer agents are drawn over them
    const inside = agents.map((a) => a[2]).filter((c) => c[0] >= R[0] && c[0] <= R[0] + R[2] && c[1] >= R[1]
                                                   && c[1] <= R[1] + R[3]);
    const r = glyphRadius(inside);
    let lines = 0;
    inPanel(R, () => {
      drawGround(cam);
      drawBases3d(f, cam);
      // Drop lines to the ground show height, where agents are few enough to leave room for them.
      if (r >= 3) for (const [, p] of agents) cam.segment(p, [p[0], p[1], 0], C.border, 1);
      lines = drawEvents(f, cam.project);
      for (const [i, p, c] of agents) {
        // Nearer agents are larger, up to 1.5 times the flat view's glyph.
        const ri = Math.min(1.5 * radius, Math.max(1.2, r * Math.sqrt(cam.distance / c[2])));
        const yaw = yawOf(f, i), reach = 2.6 * ri * c[2] / cam.focal;
        const tip = cam.project([p[0] + reach * Math.cos(yaw), p[1] + reach * Math.sin(yaw), p[2]]);
        if (tip) line(c, tip, D.teams[D.team[i]].colour, ri < 3 ? 1 : 2);
        glyph(c, ri, null, i, p[2]);
      }
      title(player.view === "chase" ? `chase view: agent ${player.follow} (drag up/down: camera height)`
                                    : "3-D view (drag: turn, wheel: zoom)", R);
    });
    return { drawnAgents: agents.length, visibleAgents: inside.length, glyphRadius: r, killLines: lines,
             camera: { eye: cam.eye, target: cam.target, azimuth: cam.azimuth, elevation: cam.elevation } };
  }
"""
