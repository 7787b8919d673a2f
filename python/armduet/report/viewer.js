/* armduet 3D view: a small perspective renderer on a 2D canvas, written for
 * armduet (no third-party code, nothing fetched). It draws each arm's links
 * as shaded tubes between its DH frame points (in a whole-arm cell its
 * capsules, red where they overlap another robot or an obstacle, the
 * closest pair marked by a dashed line, the fixed obstacles drawn), the
 * wrist spheres as shaded
 * discs of projected radius, the floor grid, pedestals and base frames, and
 * plays the runs embedded in #armduet-scene-data (world frame, metres,
 * seconds, z up). Drag to orbit, wheel to zoom, double-click to reset.
 * window.armduetView exposes ready, setTime(t), setFrame(i), setRun(i),
 * play(), pause() and state for tests. */
(function () {
  "use strict";
  var el = function (id) { return document.getElementById(id); };
  var data = JSON.parse(el("armduet-scene-data").textContent);
  var canvas = el("armduet-canvas");
  var ctx = canvas.getContext("2d");
  var slider = el("armduet-slider");
  var playBtn = el("armduet-play");
  var timeOut = el("armduet-time");
  var runSel = el("armduet-run");
  var speedSel = el("armduet-speed");
  var ticks = el("armduet-ticks");
  var status = el("armduet-status");
  var COLORS = ["#2b6cb0", "#c05621", "#2f855a", "#6b46c1", "#b7791f", "#00838f", "#b83280", "#4a5568"];
  var RED = "#e53e3e";
  var LINK_DIAMETER = 0.07;      // m, drawn thickness of the links (display only)
  var PEDESTAL_DIAMETER = 0.16;  // m

  var state = { run: 0, frame: 0, playing: false, simTime: 0, speed: 1, last: null };

  // ---------------------------------------------------------------- vectors
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function norm(a) { var n = Math.sqrt(dot(a, a)); return n > 0 ? scale(a, 1 / n) : a; }

  // ---------------------------------------------------------------- extent of the scene
  var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  function grow(p) { for (var i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } }
  data.robots.forEach(function (r) { grow(r.basePosition); r.path.forEach(grow); });
  data.runs.forEach(function (run) {
    Object.keys(run.points).forEach(function (k) { run.points[k].forEach(function (f) { f.forEach(grow); }); });
  });
  var floorZ = Math.floor((lo[2] - 0.05) * 10) / 10;
  var centre = [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (floorZ + hi[2]) / 2];
  var extent = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - floorZ, 0.5);
  var home = { yaw: -0.9, pitch: 0.5, dist: 1.75 * extent, target: centre };
  var cam = { yaw: home.yaw, pitch: home.pitch, dist: home.dist, target: home.target.slice() };

  // ---------------------------------------------------------------- camera
  var view = { eye: null, right: null, up: null, fwd: null, f: 1, cx: 0, cy: 0, w: 1, h: 1 };
  function setupCamera() {
    var cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch);
    var offset = [cp * Math.cos(cam.yaw), cp * Math.sin(cam.yaw), sp];
    view.eye = add(cam.target, scale(offset, cam.dist));
    view.fwd = norm(sub(cam.target, view.eye));
    view.right = norm(cross(view.fwd, [0, 0, 1]));
    view.up = cross(view.right, view.fwd);
    var fov = 45 * Math.PI / 180;
    view.f = (view.h / 2) / Math.tan(fov / 2);
    view.cx = view.w / 2;
    view.cy = view.h / 2;
  }
  // Screen point and depth of a world point; null behind the near plane.
  function project(p) {
    var d = sub(p, view.eye);
    var z = dot(d, view.fwd);
    if (z < 0.05) { return null; }
    return { x: view.cx + view.f * dot(d, view.right) / z, y: view.cy - view.f * dot(d, view.up) / z, z: z };
  }

  // ---------------------------------------------------------------- colours
  function shade(hex, k) {  // k > 0 lightens toward white, k < 0 darkens
    var n = parseInt(hex.slice(1), 16), c = [(n >> 16) & 255, (n >> 8) & 255, n & 255];
    c = c.map(function (v) { return Math.round(k >= 0 ? v + (255 - v) * k : v * (1 + k)); });
    return "rgb(" + c.join(",") + ")";
  }

  // ---------------------------------------------------------------- drawing
  function resize() {
    var ratio = window.devicePixelRatio || 1;
    var w = Math.max(320, canvas.parentElement.clientWidth);
    var h = Math.round(Math.min(620, Math.max(300, w * 0.58)));
    canvas.style.width = w + "px";
    canvas.style.height = h + "px";
    canvas.width = Math.round(w * ratio);
    canvas.height = Math.round(h * ratio);
    ctx.setTransform(ratio, 0, 0, ratio, 0, 0);
    view.w = w;
    view.h = h;
  }

  function segment(list, a, b, width, color, depthBias) {
    var pa = project(a), pb = project(b);
    if (!pa || !pb) { return; }
    list.push({ z: (pa.z + pb.z) / 2 + (depthBias || 0), draw: function () {
      var wa = Math.max(1, view.f * width / ((pa.z + pb.z) / 2));
      ctx.lineCap = "round";
      ctx.strokeStyle = shade(color, -0.35);
      ctx.lineWidth = wa;
      ctx.beginPath(); ctx.moveTo(pa.x, pa.y); ctx.lineTo(pb.x, pb.y); ctx.stroke();
      ctx.strokeStyle = color;
      ctx.lineWidth = wa * 0.72;
      ctx.beginPath(); ctx.moveTo(pa.x, pa.y); ctx.lineTo(pb.x, pb.y); ctx.stroke();
      ctx.strokeStyle = shade(color, 0.45);
      ctx.lineWidth = wa * 0.22;
      ctx.beginPath(); ctx.moveTo(pa.x - wa * 0.15, pa.y - wa * 0.15); ctx.lineTo(pb.x - wa * 0.15, pb.y - wa * 0.15); ctx.stroke();
    } });
  }

  function joint(list, p, radius, color) {
    var s = project(p);
    if (!s) { return; }
    list.push({ z: s.z - 1e-3, draw: function () {
      var r = Math.max(1.5, view.f * radius / s.z);
      ctx.fillStyle = shade(color, -0.5);
      ctx.beginPath(); ctx.arc(s.x, s.y, r, 0, 2 * Math.PI); ctx.fill();
    } });
  }

  function sphere(list, c, radius, color, alpha) {
    var s = project(c);
    if (!s) { return; }
    list.push({ z: s.z - radius * 0.5, draw: function () {
      var r = view.f * radius / s.z;
      var g = ctx.createRadialGradient(s.x - r * 0.35, s.y - r * 0.4, r * 0.05, s.x, s.y, r);
      g.addColorStop(0, shade(color, 0.75));
      g.addColorStop(0.55, color);
      g.addColorStop(1, shade(color, -0.45));
      ctx.globalAlpha = alpha;
      ctx.fillStyle = g;
      ctx.beginPath(); ctx.arc(s.x, s.y, r, 0, 2 * Math.PI); ctx.fill();
      ctx.globalAlpha = 1;
      ctx.lineWidth = 1;
      ctx.strokeStyle = shade(color, -0.4);
      ctx.stroke();
    } });
  }

  function line(a, b, color, width, dash) {
    var pa = project(a), pb = project(b);
    if (!pa || !pb) { return; }
    ctx.setLineDash(dash || []);
    ctx.strokeStyle = color;
    ctx.lineWidth = width;
    ctx.beginPath(); ctx.moveTo(pa.x, pa.y); ctx.lineTo(pb.x, pb.y); ctx.stroke();
    ctx.setLineDash([]);
  }

  function label(p, text, color) {
    var s = project(p);
    if (!s) { return; }
    ctx.fillStyle = color;
    ctx.font = "12px sans-serif";
    ctx.fillText(text, s.x + 4, s.y - 4);
  }

  function drawGrid() {
    var step = 0.1;
    var x0 = Math.floor((lo[0] - 0.4) / step) * step, x1 = Math.ceil((hi[0] + 0.4) / step) * step;
    var y0 = Math.floor((lo[1] - 0.4) / step) * step, y1 = Math.ceil((hi[1] + 0.4) / step) * step;
    var i, v;
    for (i = 0, v = x0; v <= x1 + 1e-9; i++, v = x0 + i * step) {
      line([v, y0, floorZ], [v, y1, floorZ], Math.abs(v) < 1e-9 ? "#a0aec0" : "#e2e8f0", 1);
    }
    for (i = 0, v = y0; v <= y1 + 1e-9; i++, v = y0 + i * step) {
      line([x0, v, floorZ], [x1, v, floorZ], Math.abs(v) < 1e-9 ? "#a0aec0" : "#e2e8f0", 1);
    }
  }

  function currentRun() { return data.runs[state.run]; }

  function render() {
    var run = currentRun(), k = state.frame;
    var colliding = run.colliding[k] === 1;
    setupCamera();
    ctx.clearRect(0, 0, view.w, view.h);
    ctx.fillStyle = "#fbfcfe";
    ctx.fillRect(0, 0, view.w, view.h);
    drawGrid();
    data.robots.forEach(function (r, i) {
      var color = COLORS[i % COLORS.length];
      var pts = run.points[r.name];
      // The task's straight-line path (dashed) and the hand's trace so far.
      for (var j = 1; j < r.path.length; j++) { line(r.path[j - 1], r.path[j], color, 1.2, [5, 4]); }
      ctx.globalAlpha = 0.8;
      for (var m = 1; m <= k; m++) { line(pts[m - 1][pts[m - 1].length - 1], pts[m][pts[m].length - 1], color, 2); }
      ctx.globalAlpha = 1;
    });
    var list = [];
    // Fixed obstacles (whole-arm cells): boxes as wire frames, spheres and capsules shaded grey.
    (data.obstacles || []).forEach(function (o) {
      if (o.type === "box") {
        var c = o.corners;
        [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]].forEach(
          function (e) { line(c[e[0]], c[e[1]], "#4a5568", 1.5); });
        label(c[7], o.name, "#4a5568");
      } else if (o.type === "sphere") {
        sphere(list, o.centre, o.radius, "#a0aec0", 0.5);
      } else if (o.type === "capsule") {
        segment(list, o.a, o.b, 2 * o.radius, "#a0aec0", 0);
      }
    });
    data.robots.forEach(function (r, i) {
      var color = COLORS[i % COLORS.length];
      var frame = run.points[r.name][k];
      var base = r.basePosition;
      if (run.capsules && run.capsules[r.name]) {
        // Whole arms: every part as its capsule, red where it overlaps another robot's.
        run.capsules[r.name][k].forEach(function (c, p) {
          var hitPart = run.hits[r.name][k][p] === 1;
          segment(list, [c[0], c[1], c[2]], [c[3], c[4], c[5]], 2 * r.capsuleRadii[p], hitPart ? RED : color, 0);
        });
        return;
      }
      segment(list, [base[0], base[1], floorZ], base, PEDESTAL_DIAMETER, "#718096", 0.02);
      for (var j = 1; j < frame.length; j++) {
        var wrist = j >= frame.length - 1;
        segment(list, frame[j - 1], frame[j], wrist ? LINK_DIAMETER * 0.6 : LINK_DIAMETER, color, 0);
      }
      for (var m = 0; m < frame.length - 1; m++) { joint(list, frame[m], LINK_DIAMETER * 0.42, color); }
      var hit = colliding;
      sphere(list, frame[frame.length - 1], r.sphereRadius, hit ? RED : color, hit ? 0.62 : 0.38);
    });
    list.sort(function (a, b) { return b.z - a.z; });
    list.forEach(function (p) { p.draw(); });
    // Base frames on top: x red, y green, z blue, 0.2 m long.
    data.robots.forEach(function (r, i) {
      var R = r.baseRotation, o = r.basePosition;
      var axes = [["#e53e3e", "x"], ["#38a169", "y"], ["#3182ce", "z"]];
      axes.forEach(function (a, c) {
        var tip = [o[0] + 0.2 * R[0][c], o[1] + 0.2 * R[1][c], o[2] + 0.2 * R[2][c]];
        line(o, tip, a[0], 2.5);
        label(tip, a[1], a[0]);
      });
      label([o[0], o[1], floorZ], r.name, COLORS[i % COLORS.length]);
    });
    // Head-up text.
    ctx.fillStyle = "#1a202c";
    ctx.font = "14px sans-serif";
    ctx.fillText(run.name + "   t = " + run.times[k].toFixed(2) + " s", 12, 22);
    ctx.font = "12px sans-serif";
    if (run.closest) {
      var c = run.closest[k];
      var partName = function (rn, p) {
        var rr = data.robots.filter(function (x) { return x.name === rn; })[0];
        return rn + " " + (rr && rr.partNames ? rr.partNames[p] : "part " + p);
      };
      ctx.fillText("closest parts: " + partName(c[0], c[1]) + " - " + partName(c[2], c[3]) + ", " +
        (run.distance[k] * 1000).toFixed(1) + " mm", 12, 40);
      var pa = run.capsules[c[0]][k][c[1]], pb = run.capsules[c[2]][k][c[3]];
      line([(pa[0] + pa[3]) / 2, (pa[1] + pa[4]) / 2, (pa[2] + pa[5]) / 2],
        [(pb[0] + pb[3]) / 2, (pb[1] + pb[4]) / 2, (pb[2] + pb[5]) / 2], colliding ? RED : "#4a5568", 1.5, [3, 3]);
    } else {
      ctx.fillText("closest wrist spheres: centres " + run.distance[k].toFixed(3) + " m apart (radius sum " +
        data.radiusSum.toFixed(3) + " m)", 12, 40);
    }
    if (colliding) {
      ctx.fillStyle = RED;
      ctx.font = "bold 14px sans-serif";
      ctx.fillText(run.closest ? "parts overlap (red)" : "wrist spheres collide", 12, 60);
    }
    timeOut.textContent = "t = " + run.times[k].toFixed(2) + " s (" + (k + 1) + " / " + run.times.length + ")";
    status.textContent = colliding ? "colliding" : "clear";
    status.className = colliding ? "armduet-bad" : "armduet-ok";
  }

  // ---------------------------------------------------------------- slider ticks at colliding instants
  function drawTicks() {
    var run = currentRun(), n = run.times.length;
    while (ticks.firstChild) { ticks.removeChild(ticks.firstChild); }
    var k = 0;
    while (k < n) {
      if (run.colliding[k] !== 1) { k++; continue; }
      var s = k;
      while (k + 1 < n && run.colliding[k + 1] === 1) { k++; }
      var tick = document.createElement("span");
      tick.className = "armduet-tick";
      var denom = Math.max(1, n - 1);
      tick.style.left = (100 * s / denom) + "%";
      tick.style.width = Math.max(0.4, 100 * (k - s) / denom) + "%";
      tick.title = "collision " + run.times[s].toFixed(2) + " - " + run.times[k].toFixed(2) + " s";
      ticks.appendChild(tick);
      k++;
    }
  }

  // ---------------------------------------------------------------- time control
  function setFrame(i) {
    var run = currentRun();
    state.frame = Math.max(0, Math.min(run.times.length - 1, Math.round(i)));
    state.simTime = run.times[state.frame];
    slider.value = String(state.frame);
    render();
    return state.frame;
  }
  function frameAt(t) {
    var times = currentRun().times, a = 0, b = times.length - 1;
    if (t <= times[0]) { return 0; }
    if (t >= times[b]) { return b; }
    while (b - a > 1) { var m = (a + b) >> 1; if (times[m] <= t) { a = m; } else { b = m; } }
    return (t - times[a] <= times[b] - t) ? a : b;
  }
  function setTime(t) { return setFrame(frameAt(t)); }
  function setRun(i) {
    var t = state.simTime;
    state.run = Math.max(0, Math.min(data.runs.length - 1, i));
    runSel.value = String(state.run);
    slider.max = String(currentRun().times.length - 1);
    drawTicks();
    return setTime(t);
  }
  function tick(now) {
    if (!state.playing) { state.last = null; return; }
    if (state.last !== null) {
      var run = currentRun();
      state.simTime += (now - state.last) / 1000 * state.speed;
      var end = run.times[run.times.length - 1];
      if (state.simTime >= end) { state.simTime = end; pause(); }
      var t = state.simTime;
      state.frame = frameAt(t);
      slider.value = String(state.frame);
      render();
      state.simTime = t;
    }
    state.last = now;
    if (state.playing) { window.requestAnimationFrame(tick); }
  }
  function play() {
    var run = currentRun();
    if (state.frame >= run.times.length - 1) { setFrame(0); }
    state.playing = true;
    state.last = null;
    playBtn.textContent = "Pause";
    window.requestAnimationFrame(tick);
  }
  function pause() {
    state.playing = false;
    playBtn.textContent = "Play";
  }

  // ---------------------------------------------------------------- input
  playBtn.addEventListener("click", function () { if (state.playing) { pause(); } else { play(); } });
  slider.addEventListener("input", function () { pause(); setFrame(Number(slider.value)); });
  speedSel.addEventListener("change", function () { state.speed = Number(speedSel.value); });
  runSel.addEventListener("change", function () { setRun(Number(runSel.value)); });
  var drag = null;
  canvas.addEventListener("pointerdown", function (e) {
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener("pointermove", function (e) {
    if (!drag) { return; }
    cam.yaw -= (e.clientX - drag.x) * 0.008;
    cam.pitch = Math.max(-0.2, Math.min(1.5, cam.pitch + (e.clientY - drag.y) * 0.008));
    drag = { x: e.clientX, y: e.clientY };
    render();
  });
  canvas.addEventListener("pointerup", function () { drag = null; });
  canvas.addEventListener("pointercancel", function () { drag = null; });
  canvas.addEventListener("wheel", function (e) {
    e.preventDefault();
    cam.dist = Math.max(0.3 * extent, Math.min(8 * extent, cam.dist * Math.exp(e.deltaY * 0.0012)));
    render();
  }, { passive: false });
  canvas.addEventListener("dblclick", function () {
    cam.yaw = home.yaw; cam.pitch = home.pitch; cam.dist = home.dist; cam.target = home.target.slice();
    render();
  });
  canvas.addEventListener("keydown", function (e) {
    if (e.key === " ") { e.preventDefault(); if (state.playing) { pause(); } else { play(); } }
    if (e.key === "ArrowRight") { pause(); setFrame(state.frame + 1); }
    if (e.key === "ArrowLeft") { pause(); setFrame(state.frame - 1); }
  });
  window.addEventListener("resize", function () { resize(); render(); });

  // ---------------------------------------------------------------- start
  data.runs.forEach(function (r, i) {
    var o = document.createElement("option");
    o.value = String(i);
    o.textContent = r.name;
    runSel.appendChild(o);
  });
  runSel.disabled = data.runs.length < 2;
  resize();
  setRun(data.highlightRun || 0);
  setFrame(0);
  window.armduetView = {
    ready: true,
    setTime: setTime,
    setFrame: setFrame,
    setRun: setRun,
    play: play,
    pause: pause,
    state: function () {
      var run = currentRun();
      return { run: state.run, frame: state.frame, time: run.times[state.frame], frames: run.times.length,
        playing: state.playing, colliding: run.colliding[state.frame] === 1 };
    }
  };
}());
