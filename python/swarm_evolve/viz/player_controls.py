"""The HTML player's controls (JavaScript): drawing a frame and its #state, playback, the buttons and
selects, mouse wheel zoom and drag, and the URL options read at start.

Part of the player script of swarm_evolve.viz.player_page: it uses that file's core and the drawing parts.
"""

SCRIPT = r"""
  function draw() {
    const f = player.frame, look = lookAt(f);
    ctx.fillStyle = rgb(C.background); ctx.fillRect(0, 0, cssSize[0], cssSize[1]);
    const drawn = player.view === "2d" ? drawFlat(f, look) : draw3d(f, look);
    const header = drawHeader(f);
    drawLegend();
    Object.assign(player, drawn, { centre: look.centre });
    ui.scrub.value = String(f);
    const box = canvas.getBoundingClientRect();  // where the drawing is on the page, for screenshots
    const followPos = player.follow >= 0 ? followedPosition(f) : null;
    ui.state.textContent = JSON.stringify({
      frame: f, nFrames, t: T[f], view: player.view, follow: player.follow, followPos, zoom: player.zoom,
      fit: player.fit, centre: look.centre, canvas: [box.left, box.top, box.width, box.height], header,
      window: [window.innerWidth, window.innerHeight], ...drawn });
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
    player.zoom = clampZoom(Number.isFinite(z) && z > 0 ? z : 1);
    ui.zoom.textContent = `${+player.zoom.toPrecision(3)}x`;
  }

  function setFit(on) { player.fit = on; ui.fit.checked = on; }

  // The chase camera needs an agent (the followed one, else the first alive) and keeps its own distance.
  function setView(name) {
    player.view = ["2d", "3d", "chase"].includes(name) ? name : "2d";
    if (player.view === "chase") {
      if (player.follow < 0) setFollow(liveAgents(player.frame)[0] ?? 0);
      setFit(false);
    }
    ui.view.value = player.view;
  }

  // Zooming by a factor keeps the world point under the cursor in place (top view, nothing followed).
  function zoomBy(factor, at) {
    const old = fitScale * player.zoom;
    setFit(false);
    setZoom(player.zoom * factor);
    const top = L.top, s = fitScale * player.zoom;
    if (at && player.view === "2d" && player.follow < 0 && at[0] >= top[0] && at[0] <= top[0] + top[2]
        && at[1] >= top[1] && at[1] <= top[1] + top[3]) {
      const dx = at[0] - (top[0] + top[2] / 2), dy = at[1] - (top[1] + top[3] / 2);
      pan = [pan[0] + dx / old - dx / s, pan[1] - dy / old + dy / s];
    }
    draw();
  }

  // Dragging pans the top view (and stops following) or turns the 3-D camera.
  function dragBy(dx, dy) {
    if (player.view === "2d") {
      pan = player.centre.slice();
      setFollow(-1); setFit(false);
      const s = fitScale * player.zoom;
      pan = [pan[0] - dx / s, pan[1] + dy / s];
    } else {
      if (player.view === "3d") player.azimuth = (player.azimuth - 0.4 * dx) % 360;
      player.elevation = Math.min(89, Math.max(2, player.elevation + 0.4 * dy));
    }
    draw();
  }

  const canvasPoint = (e) => { const b = canvas.getBoundingClientRect(); return [e.clientX - b.left, e.clientY - b.top]; };
  let dragging = null;
  canvas.addEventListener("wheel", (e) => { e.preventDefault(); zoomBy(Math.exp(-e.deltaY / 500), canvasPoint(e)); },
                          { passive: false });
  canvas.addEventListener("pointerdown", (e) => { dragging = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointermove", (e) => {
    if (!dragging) return;
    const dx = e.clientX - dragging[0], dy = e.clientY - dragging[1];
    dragging = [e.clientX, e.clientY];
    if (dx || dy) dragBy(dx, dy);
  });
  canvas.addEventListener("pointerup", () => { dragging = null; });

  D.team.forEach((k, i) => ui.follow.add(new Option(`${i}: ${D.teams[k].name} ${D.kind[i]}`, String(i))));
  ui.scrub.max = String(nFrames - 1);
  ui.play.addEventListener("click", () => (player.playing ? pause() : play()));
  ui.scrub.addEventListener("input", () => { pause(); seek(ui.scrub.value); });
  ui.view.addEventListener("change", () => { setView(ui.view.value); draw(); });
  ui.follow.addEventListener("change", () => { setFollow(Number(ui.follow.value)); draw(); });
  ui.zoomIn.addEventListener("click", () => zoomBy(1.5));
  ui.zoomOut.addEventListener("click", () => zoomBy(1 / 1.5));
  ui.fit.addEventListener("change", () => { setFit(ui.fit.checked); draw(); });
  // Whenever the window changes size (also while the page was still unpacking its tracks), lay it out again.
  new ResizeObserver(() => { resize(); if (player.ready) draw(); }).observe(document.documentElement);
  document.addEventListener("keydown", (e) => {
    if (e.target.tagName === "SELECT") return;
    if (e.key === " ") { e.preventDefault(); player.playing ? pause() : play(); }
    if (e.key === "ArrowRight") { pause(); seek(player.frame + 1); }
    if (e.key === "ArrowLeft") { pause(); seek(player.frame - 1); }
  });

  const query = new URLSearchParams(location.search), number = (key) => Number(query.get(key));
  setFit(query.has("fit") ? query.get("fit") === "1" : player.fit);
  if (query.has("follow")) setFollow(number("follow"));
  if (query.has("zoom")) { setFit(false); setZoom(number("zoom")); }
  if (query.has("centre")) {
    const c = query.get("centre").split(",").map(Number);
    if (c.length === 2 && c.every(Number.isFinite)) { setFit(false); pan = c; }
  }
  if (query.has("azimuth") && Number.isFinite(number("azimuth"))) player.azimuth = number("azimuth");
  if (query.has("elevation") && Number.isFinite(number("elevation"))) {
    player.elevation = Math.min(89, Math.max(2, number("elevation")));
  }
  setView(query.get("view"));
  seek(query.get("seek") === "end" ? nFrames - 1 : query.get("seek"));
  player.ready = true;
  if (query.get("play") === "1") play();
"""
