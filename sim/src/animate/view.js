// kanesim animate: draws the bodies of the data element on a 2D canvas with its own
// perspective projection, and replays their motion. No library, no request.
// Page address fragment (all optional, joined by &): t=SECONDS (show that time),
// paused, speed=FRACTION (of real time), az=DEG, el=DEG (view direction), zoom=FACTOR,
// labels=0 (hide the body names). Nothing here catches an error: any goes to the console.
"use strict";
(function () {
  const data = JSON.parse(document.getElementById("kanesim-data").textContent);
  const T = data.t;
  const nb = data.bodies.length;
  const t0 = T[0];
  const t1 = T[T.length - 1];
  const R = data.radius;
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const ui = {
    play: document.getElementById("play"),
    time: document.getElementById("time"),
    speed: document.getElementById("speed"),
    clock: document.getElementById("clock"),
    labels: document.getElementById("labels"),
  };
  const COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
    "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"];
  const AXIS_COLORS = ["#e41a1c", "#1a9e3a", "#1f4fd6"];
  const state = {
    t: t0, playing: true, speed: data.speed, az: -60, el: 30, zoom: 1,
    target: data.center.slice(), labels: true, last: null,
  };

  // Vector helpers.
  const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
  const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
  const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => scale(a, 1 / Math.hypot(a[0], a[1], a[2]));
  const mulv = (m, v) => [dot(m[0], v), dot(m[1], v), dot(m[2], v)];

  // The world's horizontal axes e1, e2 and its up axis.
  const up = unit(data.up);
  const seed = Math.abs(up[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  const e1 = unit(sub(seed, scale(up, dot(seed, up))));
  const e2 = cross(up, e1);

  const maxMass = Math.max(0, ...data.bodies.map((b) => b.mass));

  function rotation(q) {
    const [w, x, y, z] = q;
    return [
      [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
      [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
      [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ];
  }

  // The index k of the frame with T[k] <= t < T[k + 1] (clamped).
  function frameIndex(t) {
    let lo = 0;
    let hi = T.length - 1;
    if (t <= T[0]) return 0;
    if (t >= T[hi]) return hi;
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (T[mid] <= t) lo = mid; else hi = mid;
    }
    return lo;
  }

  // Every body's pose at time t: positions interpolated linearly, rotations by the
  // normalised linear interpolation of the quaternions.
  function posesAt(t) {
    const k = frameIndex(t);
    const a = data.frames[k];
    const b = data.frames[Math.min(k + 1, T.length - 1)];
    const span = k + 1 < T.length ? T[k + 1] - T[k] : 0;
    const s = span > 0 ? Math.min(1, Math.max(0, (t - T[k]) / span)) : 0;
    const out = [];
    for (let i = 0; i < nb; i++) {
      const j = 7 * i;
      const o = [0, 1, 2].map((c) => a[j + c] + s * (b[j + c] - a[j + c]));
      const q = [3, 4, 5, 6].map((c) => a[j + c] + s * (b[j + c] - a[j + c]));
      const n = Math.hypot(q[0], q[1], q[2], q[3]);
      out.push({ o: o, r: rotation(q.map((c) => c / n)) });
    }
    return out;
  }

  function camera() {
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    const az = (state.az * Math.PI) / 180;
    const el = (state.el * Math.PI) / 180;
    const level = add(scale(e1, Math.cos(az)), scale(e2, Math.sin(az)));
    const dir = add(scale(level, Math.cos(el)), scale(up, Math.sin(el)));
    const dist = 4 * R;
    const eye = add(state.target, scale(dir, dist));
    const fwd = scale(dir, -1);
    const right = unit(cross(fwd, up));
    const camUp = cross(right, fwd);
    return { w: w, h: h, eye: eye, fwd: fwd, right: right, up: camUp,
      focal: state.zoom * Math.min(w, h) * 1.8, dist: dist };
  }

  // Canvas pixel coordinates and depth of the point p, or null behind the near plane.
  function project(p, cam) {
    const v = sub(p, cam.eye);
    const z = dot(v, cam.fwd);
    if (z < 0.05 * R) return null;
    return [cam.w / 2 + (cam.focal * dot(v, cam.right)) / z,
      cam.h / 2 - (cam.focal * dot(v, cam.up)) / z, z];
  }

  function scene(poses, cam) {
    const items = [];
    const labels = [];
    const line = (p, q, color, width) => {
      const a = project(p, cam);
      const b = project(q, cam);
      if (a && b) items.push({ depth: (a[2] + b[2]) / 2, a: a, b: b, color: color, width: width });
    };
    const origin = [0, 0, 0];
    ["x", "y", "z"].forEach((name, c) => {
      const tip = [0, 0, 0];
      tip[c] = 0.15 * R;
      line(origin, tip, AXIS_COLORS[c], 1);
    });
    const n = project(origin, cam);
    if (n) labels.push({ at: n, text: "N", mass: -1 });
    data.bodies.forEach((body, i) => {
      const pose = poses[i];
      const color = COLORS[i % COLORS.length];
      const at = (offset) => add(pose.o, mulv(pose.r, offset));
      if (!body.free) {
        line(body.parent >= 0 ? poses[body.parent].o : origin, pose.o, color, 2);
      }
      for (let c = 0; c < 3; c++) {
        const axis = [0, 0, 0];
        axis[c] = 0.06 * R;
        line(pose.o, at(axis), AXIS_COLORS[c], 1);
      }
      for (const point of body.points) line(pose.o, at(point.at), color, 2);
      const cm = at(body.cm);
      if (Math.hypot(body.cm[0], body.cm[1], body.cm[2]) > 0) line(pose.o, cm, color, 2);
      if (body.mass > 0 && maxMass > 0) box(items, pose, body, color, cam);
      const where = project(body.mass > 0 ? cm : pose.o, cam);
      if (where) labels.push({ at: where, text: body.name, mass: body.mass });
    });
    items.sort((p, q) => q.depth - p.depth);
    // Heavier bodies are labelled first; a label that would overlap one already placed
    // is left out (the order is stable, so the picture is the same every time).
    labels.sort((p, q) => q.mass - p.mass);
    return { items: items, labels: labels };
  }

  // A cube at the mass centre, turned with the body, its side growing with the mass.
  function box(items, pose, body, color, cam) {
    const h = R * Math.max(0.012, 0.04 * Math.cbrt(body.mass / maxMass));
    const corner = (sx, sy, sz) => project(add(pose.o, mulv(pose.r,
      [body.cm[0] + sx * h, body.cm[1] + sy * h, body.cm[2] + sz * h])), cam);
    const faces = [
      [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1]],
      [[-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]],
      [[-1, -1, -1], [1, -1, -1], [1, -1, 1], [-1, -1, 1]],
      [[-1, 1, -1], [1, 1, -1], [1, 1, 1], [-1, 1, 1]],
      [[-1, -1, -1], [-1, 1, -1], [-1, 1, 1], [-1, -1, 1]],
      [[1, -1, -1], [1, 1, -1], [1, 1, 1], [1, -1, 1]],
    ];
    for (const face of faces) {
      const pts = face.map((c) => corner(c[0], c[1], c[2]));
      if (pts.some((p) => p === null)) continue;
      const depth = pts.reduce((s, p) => s + p[2], 0) / 4;
      items.push({ depth: depth, poly: pts, color: color });
    }
  }

  function draw() {
    const dpr = window.devicePixelRatio || 1;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
      canvas.width = Math.round(w * dpr);
      canvas.height = Math.round(h * dpr);
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, w, h);
    const cam = camera();
    const drawn = scene(posesAt(state.t), cam);
    ctx.lineCap = "round";
    for (const item of drawn.items) {
      if (item.poly) {
        ctx.beginPath();
        ctx.moveTo(item.poly[0][0], item.poly[0][1]);
        for (let i = 1; i < 4; i++) ctx.lineTo(item.poly[i][0], item.poly[i][1]);
        ctx.closePath();
        ctx.globalAlpha = 0.45;
        ctx.fillStyle = item.color;
        ctx.fill();
        ctx.globalAlpha = 1;
        ctx.strokeStyle = item.color;
        ctx.lineWidth = 1;
        ctx.stroke();
      } else {
        ctx.beginPath();
        ctx.moveTo(item.a[0], item.a[1]);
        ctx.lineTo(item.b[0], item.b[1]);
        ctx.strokeStyle = item.color;
        ctx.lineWidth = item.width;
        ctx.stroke();
      }
    }
    if (state.labels) {
      ctx.font = "12px sans-serif";
      ctx.fillStyle = "#222222";
      const placed = [];
      for (const l of drawn.labels) {
        const width = ctx.measureText(l.text).width;
        const box = [l.at[0] + 6, l.at[1] - 18, l.at[0] + 8 + width, l.at[1] - 4];
        const overlaps = placed.some((b) =>
          box[0] < b[2] && b[0] < box[2] && box[1] < b[3] && b[1] < box[3]);
        if (overlaps) continue;
        placed.push(box);
        ctx.fillText(l.text, l.at[0] + 6, l.at[1] - 6);
      }
    }
    ui.clock.textContent = "t = " + state.t.toFixed(6) + " s, " + state.speed + "\u00d7 real time";
    ui.time.value = String(state.t);
    ui.play.textContent = state.playing ? "pause" : "play";
    document.documentElement.dataset.drawn = String(state.t);
  }

  function tick(now) {
    if (!state.playing) {
      state.last = null;
      return;
    }
    if (state.last !== null && t1 > t0) {
      const advanced = state.t + ((now - state.last) / 1000) * state.speed;
      state.t = advanced > t1 ? t0 + ((advanced - t0) % (t1 - t0)) : advanced;
    }
    state.last = now;
    draw();
    window.requestAnimationFrame(tick);
  }

  function setPlaying(playing) {
    const was = state.playing;
    state.playing = playing;
    if (playing && !was) window.requestAnimationFrame(tick);
    draw();
  }

  function speedOptions() {
    const speeds = data.speeds.slice();
    if (!speeds.includes(state.speed)) speeds.push(state.speed);
    speeds.sort((a, b) => b - a);
    ui.speed.textContent = "";
    for (const s of speeds) {
      const option = document.createElement("option");
      option.value = String(s);
      option.textContent = s + "\u00d7";
      ui.speed.appendChild(option);
    }
    ui.speed.value = String(state.speed);
  }

  function applyHash() {
    const text = window.location.hash.replace(/^#/, "");
    if (text === "") return;
    state.playing = true;
    for (const part of text.split("&")) {
      const eq = part.indexOf("=");
      const key = eq < 0 ? part : part.slice(0, eq);
      const value = eq < 0 ? "" : decodeURIComponent(part.slice(eq + 1));
      const number = Number(value);
      const good = value !== "" && Number.isFinite(number);
      if (key === "paused") state.playing = false;
      else if (key === "t" && good) state.t = Math.min(t1, Math.max(t0, number));
      else if (key === "speed" && good && number > 0) state.speed = number;
      else if (key === "az" && good) state.az = number;
      else if (key === "el" && good) state.el = Math.min(89, Math.max(-89, number));
      else if (key === "zoom" && good && number > 0) state.zoom = number;
      else if (key === "labels") state.labels = value !== "0";
      else console.warn("kanesim animate: ignoring #" + part + " in the page address");
    }
    ui.labels.checked = state.labels;
    speedOptions();
  }

  // Controls.
  ui.time.min = String(t0);
  ui.time.max = String(t1);
  ui.play.addEventListener("click", () => setPlaying(!state.playing));
  ui.time.addEventListener("input", () => { state.t = Number(ui.time.value); draw(); });
  ui.speed.addEventListener("change", () => { state.speed = Number(ui.speed.value); draw(); });
  ui.labels.addEventListener("change", () => { state.labels = ui.labels.checked; draw(); });
  let drag = null;
  canvas.addEventListener("pointerdown", (e) => {
    drag = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const dx = e.clientX - drag.x;
    const dy = e.clientY - drag.y;
    drag.x = e.clientX;
    drag.y = e.clientY;
    if (drag.pan) {
      const cam = camera();
      const per = cam.dist / cam.focal;
      state.target = add(state.target, add(scale(cam.right, -dx * per), scale(cam.up, dy * per)));
    } else {
      state.az -= dx * 0.4;
      state.el = Math.min(89, Math.max(-89, state.el + dy * 0.4));
    }
    draw();
  });
  canvas.addEventListener("pointerup", () => { drag = null; });
  canvas.addEventListener("contextmenu", (e) => e.preventDefault());
  canvas.addEventListener("wheel", (e) => {
    e.preventDefault();
    state.zoom *= Math.exp(-e.deltaY * 0.001);
    draw();
  }, { passive: false });
  window.addEventListener("resize", draw);
  window.addEventListener("hashchange", () => {
    const was = state.playing;
    applyHash();
    if (state.playing && !was) window.requestAnimationFrame(tick);
    draw();
  });

  // For tests and the console: where a point of N appears on the canvas (CSS pixels).
  window.kanesimView = {
    project: (p) => { const q = project(p, camera()); return q && [q[0], q[1]]; },
    time: () => state.t,
    draw: draw,
  };

  speedOptions();
  applyHash();
  draw();
  if (state.playing) window.requestAnimationFrame(tick);
})();
