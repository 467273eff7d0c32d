// The viewer's page (lwr-report --viewer; embedded by viewer_bundle.py after viewer_scene.js): the
// layouts (one run; the shown runs side by side, one pane each, one camera; the shown runs
// overlaid, the others ghosted on the selected one), the timeline, the plots, the URL fragment.
"use strict";
const $ = (id) => document.getElementById(id);
function fail(msg) { $("status").textContent = "error: " + msg; throw new Error(msg); }

const canvas = $("view");
let renderer;
try {
  renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: true, preserveDrawingBuffer: true});
} catch (e) { fail("no WebGL: " + e.message); }
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setScissorTest(true);
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
camera.up.set(0, 0, 1);
const controls = new THREE.OrbitControls(camera, canvas);
controls.addEventListener("change", () => draw());

// A colour per run (its index in the file) for the plots of several runs and the pane labels.
const RUN_COLORS = ["#222222", "#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"];
const runColor = (r) => RUN_COLORS[DATA.runs.indexOf(r) % RUN_COLORS.length];
// view: where the camera starts (front left, from above, from the side), until the mouse moves it.
let layout = "single", primary = null, panes = [], time = 0, view = "front";

function shownRuns() {
  if (layout === "single") return [primary];
  const checked = new Set([...document.querySelectorAll("#shown input:checked")].map((e) => e.value));
  return DATA.runs.filter((r) => r === primary || checked.has(r.name));
}
const sameObstacles = (a, b) => JSON.stringify(a.obstacles) === JSON.stringify(b.obstacles);

// The panes: one scene per run side by side, else one scene (with the ghosts when overlaid).
function build() {
  const runs = shownRuns();
  if (layout === "side") {
    panes = runs.map((r) => ({scene: makeStage(), views: [new RunView(r, false, false)], run: r}));
  } else {
    const views = [new RunView(primary, false, false)];
    for (const r of runs) if (r !== primary) views.push(new RunView(r, true, sameObstacles(r, primary)));
    panes = [{scene: makeStage(), views: views, run: primary}];
  }
  for (const p of panes) for (const v of p.views) p.scene.add(v.group);
  const box = sceneBox(runs);
  const mid = box.getCenter(new THREE.Vector3()), size = box.getSize(new THREE.Vector3()).length();
  // From the front left, at a distance that holds the runs; farther in narrow panes (side by side),
  // whose width, not height, must hold the scene.
  const aspect = canvas.clientWidth / panes.length / Math.max(1, canvas.clientHeight), far = Math.max(1, 1.1 / aspect);
  controls.target.copy(mid);
  const eye = {front: [-0.55, -1.1, 0.6], top: [0, -0.02, 1.9], side: [1.25, 0, 0.3]}[view];
  camera.position.set(mid.x + eye[0] * size * far, mid.y + eye[1] * size * far, mid.z + eye[2] * size * far);
  controls.update();
  const tEnd = Math.max(...runs.map((r) => r.t[r.t.length - 1]));
  $("slider").max = tEnd;
  $("slider").step = primary.t[1] - primary.t[0];
  $("labels").innerHTML = "";
  if (layout === "side") {
    for (const p of panes) {
      const s = document.createElement("span");
      s.textContent = p.run.name + (p.run === primary ? " (plots)" : "");
      s.style.color = runColor(p.run);
      $("labels").appendChild(s);
    }
  }
}

function setTime(t) {
  time = Math.max(0, Math.min(parseFloat($("slider").max), t));
  for (const p of panes) for (const v of p.views) v.setTime(time);
  const k = nearestTick(primary, time), mode = primary.mode_names[primary.mode[k]];
  $("slider").value = time;
  $("time").textContent = "t = " + primary.t[k].toFixed(3) + " s";
  $("mode").textContent = primary.name + " mode: " + mode;
  $("mode").style.color = DATA.style.mode_colors[mode] || "#000";
  $("force").textContent = primary.force[k] > 0 ? "contact " + primary.force[k].toFixed(1) + " N" : "";
  draw();
  drawPlots();
}

// Renders each pane into its part of the canvas; window.lwrViewer.panes (and #status's
// data-camera) hold each pane's run, rectangle in page pixels, and the camera's view and
// projection matrices (column-major, three.js): what tests project the model's points with.
function draw() {
  const w = canvas.clientWidth, h = canvas.clientHeight, ratio = renderer.getPixelRatio();
  if (canvas.width !== Math.floor(w * ratio) || canvas.height !== Math.floor(h * ratio)) renderer.setSize(w, h, false);
  const rect = canvas.getBoundingClientRect(), pw = w / panes.length, info = [];
  camera.aspect = pw / h;
  camera.updateProjectionMatrix();
  panes.forEach((p, i) => {
    renderer.setViewport(i * pw, 0, pw, h);
    renderer.setScissor(i * pw, 0, pw, h);
    renderer.render(p.scene, camera);
    info.push({run: p.run.name, rect: [rect.left + window.scrollX + i * pw, rect.top + window.scrollY, pw, h],
               view: camera.matrixWorldInverse.elements.slice(), projection: camera.projectionMatrix.elements.slice()});
  });
  window.lwrViewer = {panes: info, time: time, layout: layout};
  $("status").dataset.camera = JSON.stringify(info);
}

// ---- the plots: the selected run's mode shading and curves; with several runs shown, the
// force and error plots hold each shown run's curve in its colour (the selected one thicker).
function plot(cv, curves, hlines, ylabel, names) {
  const w = cv.width = cv.clientWidth, h = cv.height = cv.clientHeight;
  const ctx = cv.getContext("2d");
  const L = 40, R = 8, T = 14, B = 18, t0 = 0, t1 = parseFloat($("slider").max) || 1, t = primary.t;
  let ymax = 1e-9;
  for (const c of curves) for (const v of c.v) if (v !== null && v > ymax) ymax = v;
  for (const hl of hlines) ymax = Math.max(ymax, hl[0]);
  ymax *= 1.08;
  const X = (x) => L + (x - t0) / (t1 - t0) * (w - L - R), Yp = (y) => h - B - y / ymax * (h - T - B);
  ctx.clearRect(0, 0, w, h);
  for (let a = 0; a < t.length;) {  // the selected run's mode intervals
    let b = a;
    while (b < t.length && primary.mode[b] === primary.mode[a]) ++b;
    const shade = DATA.style.mode_shades[primary.mode_names[primary.mode[a]]];
    if (shade) { ctx.fillStyle = shade; ctx.fillRect(X(t[a]), T, X(t[Math.min(b, t.length - 1)]) - X(t[a]), h - T - B); }
    a = b;
  }
  for (const c of curves) {
    ctx.strokeStyle = c.color; ctx.lineWidth = c.width || 1; ctx.beginPath();
    c.v.forEach((v, k) => { if (k === 0) ctx.moveTo(X(c.t[k]), Yp(v)); else ctx.lineTo(X(c.t[k]), Yp(v)); });
    ctx.stroke();
  }
  ctx.lineWidth = 1; ctx.setLineDash([5, 3]); ctx.strokeStyle = "#000";
  for (const [y, name] of hlines) {
    ctx.beginPath(); ctx.moveTo(L, Yp(y)); ctx.lineTo(w - R, Yp(y)); ctx.stroke();
    ctx.fillStyle = "#000"; ctx.fillText(name, w - R - 50, Yp(y) - 2);
  }
  ctx.setLineDash([]);
  ctx.strokeStyle = "#000"; ctx.beginPath(); ctx.moveTo(X(time), T); ctx.lineTo(X(time), h - B); ctx.stroke();
  ctx.fillStyle = "#333"; ctx.font = "11px sans-serif";
  ctx.fillText(ylabel, 4, 11);
  ctx.fillText(ymax.toPrecision(3), 2, T + 8);
  ctx.fillText("0", L - 10, h - B);
  ctx.fillText("0 s", L, h - 4);
  ctx.fillText(t1.toFixed(1) + " s", w - R - 30, h - 4);
  (names || []).forEach(([name, color], i) => { ctx.fillStyle = color; ctx.fillText(name, w - R - 60, T + 12 + 12 * i); });
  cv.onclick = (e) => { stop(); setTime(t0 + (e.offsetX - L) / (w - L - R) * (t1 - t0)); };
}
function drawPlots() {
  const p = primary, runs = shownRuns(), several = runs.length > 1;
  const absr = [0, 1, 2, 3, 4, 5, 6].map((j) => ({t: p.t, v: p.r.map((row) => Math.abs(row[j])),
                                                  color: DATA.style.joint_colors[j]}));
  const th = Object.entries(p.thresholds).map(([k, v]) => [v, k]);
  plot($("rplot"), absr, th, "|r_j| (N·m), joints 1..7 of " + p.name);
  const each = (key, single) => (several ? runs : [p]).map((r) => ({t: r.t, v: r[key],
    color: several ? runColor(r) : single, width: several && r === p ? 2 : 1}));
  const names = several ? runs.map((r) => [r.name, runColor(r)]) : [];
  plot($("fplot"), each("force", DATA.style.force_color), [], "contact force (N)", names);
  plot($("pplot"), each("e_pos_mm", "#333333"), [], "position error |e_pos| (mm)", names);
  plot($("oplot"), each("e_ori_deg", "#333333"), [], "orientation error (deg)", names);
}

// ---- the timeline: slider, play, speed
let playing = false, last = 0;
function stop() { playing = false; $("play").textContent = "play"; }
function frame(now) {
  if (!playing) return;
  const end = parseFloat($("slider").max), t = time + (now - last) / 1000 * parseFloat($("speed").value);
  last = now;
  if (t >= end) stop();
  setTime(Math.min(t, end));
  if (playing) requestAnimationFrame(frame);
}
$("play").onclick = () => {
  if (playing) { stop(); return; }
  playing = true;
  $("play").textContent = "pause";
  if (time >= parseFloat($("slider").max)) setTime(0);
  last = performance.now();
  requestAnimationFrame(frame);
};
$("slider").oninput = (e) => { stop(); setTime(parseFloat(e.target.value)); };
$("run").onchange = (e) => select(e.target.value, layout);
$("layout").onchange = (e) => select(primary.name, e.target.value);
window.onresize = () => { draw(); drawPlots(); };
// A click (not a drag) on a pane of the side-by-side layout selects its run.
let down = null;
canvas.addEventListener("pointerdown", (e) => { down = [e.offsetX, e.offsetY]; });
canvas.addEventListener("pointerup", (e) => {
  if (!down || layout !== "side" || Math.hypot(e.offsetX - down[0], e.offsetY - down[1]) > 4) return;
  const p = panes[Math.floor(e.offsetX / (canvas.clientWidth / panes.length))];
  if (p && p.run !== primary) select(p.run.name, layout);
});

function select(name, newLayout) {
  const r = DATA.runs.find((x) => x.name === name);
  if (!r) fail("no run '" + name + "' in this page; allowed: " + DATA.runs.map((x) => x.name).join(", "));
  if (!["single", "side", "overlay"].includes(newLayout)) fail("layout '" + newLayout + "'; allowed: single, side, overlay");
  primary = r;
  layout = newLayout;
  $("run").value = name;
  $("layout").value = layout;
  $("shown").style.display = layout === "single" ? "none" : "";
  build();
  setTime(time);
}

// ---- start: the URL's fragment may choose the run, the time, the layout and the runs shown
// and the camera's start (#run=test2&t=0.35&layout=side&runs=test1,test2,test3&view=top; default:
// all runs shown, view=front)
const hash = new URLSearchParams(location.hash.slice(1));
const wanted = hash.get("runs") ? hash.get("runs").split(",") : DATA.runs.map((r) => r.name);
for (const r of DATA.runs) {
  const o = document.createElement("option");
  o.value = o.textContent = r.name;
  $("run").appendChild(o);
  const label = document.createElement("label"), box = document.createElement("input");
  box.type = "checkbox";
  box.value = r.name;
  box.checked = wanted.includes(r.name);
  box.onchange = () => select(primary.name, layout);
  label.append(box, " " + r.name);
  label.style.color = runColor(r);
  $("shown").appendChild(label);
}
time = parseFloat(hash.get("t") || "0");
view = hash.get("view") || "front";
if (!["front", "top", "side"].includes(view)) fail("view '" + view + "'; allowed: front, top, side");
select(hash.get("run") || DATA.runs[0].name, hash.get("layout") || "single");
const gl = renderer.getContext();
if (!gl || gl.isContextLost()) fail("the WebGL context is lost");
if (!$("status").textContent.startsWith("error")) {
  $("status").textContent = "ready: " + primary.name + " t = " + primary.t[nearestTick(primary, time)].toFixed(3) + " s";
}
