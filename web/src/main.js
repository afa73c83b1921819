// The acdm web configurator: one page over the JSON endpoints of `acdm serve`.
// Every number shown comes from the server (the library); this file only draws.
import * as THREE from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { TransformControls } from "three/examples/jsm/controls/TransformControls.js";
import katex from "katex";
import "katex/dist/katex.min.css";
import "./style.css";

const $ = (id) => document.getElementById(id);
// bindings: every binding seen (the file's and the user's choices), by instance name, so
// that an instance dropped while editing the expression gets its binding back.
const state = { robot: null, bindings: {}, types: [], model: null, q: [], unit: "mm", scale: 1000 };

// Requests and debounce timers in flight (tests wait for 0 before reading the page).
let pending = 0;
function busy(delta) {
  pending += delta;
  document.body.dataset.pending = String(pending);
}
function later(timer, fn, ms) {
  if (timer.id !== null) clearTimeout(timer.id);
  else busy(1);
  timer.id = setTimeout(() => { timer.id = null; busy(-1); fn(); }, ms);
}

async function call(path, body) {
  busy(1);
  try {
    return await request(path, body);
  } finally {
    busy(-1);
  }
}
async function request(path, body) {
  const res = await fetch(path, body === undefined ? {} : {
    method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body),
  });
  const data = await res.json().catch(() => ({ error: { message: `HTTP ${res.status}` } }));
  if (!res.ok) throw new Error(data.error ? data.error.message : `HTTP ${res.status}`);
  return data;
}

function status(text, bad = false) {
  const s = $("status");
  s.textContent = text;
  s.className = bad ? "bad" : "";
}

function fmt(v, digits = 3) {
  const x = Math.abs(v) < 1e-9 ? 0 : v;
  return x.toFixed(digits);
}

// ---------- expression editor with live parsing ----------
const parseTimer = { id: null };
let parseSeq = 0;
function escapeHtml(s) {
  return s.replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;");
}
function showMarker(text, line, column) {
  const lines = text.split("\n");
  let html = "";
  lines.forEach((l, i) => {
    if (i + 1 === line) {
      const c = Math.max(0, column - 1);
      const ch = l.slice(c, c + 1) || " ";
      html += escapeHtml(l.slice(0, c)) +
        `<mark id="error-mark" data-line="${line}" data-column="${column}">${escapeHtml(ch)}</mark>` +
        escapeHtml(l.slice(c + 1));
    } else html += escapeHtml(l);
    if (i < lines.length - 1) html += "\n";
  });
  $("backdrop").innerHTML = html + "\n";
}
async function onExpression() {
  const text = $("expr").value;
  const seq = ++parseSeq;
  let res;
  try {
    res = await call("/api/parse", { expression: text });
  } catch (e) {
    status(e.message, true);
    return;
  }
  if (seq !== parseSeq) return;
  const err = $("parse-error");
  if (!res.ok) {
    const e = res.error;
    $("dof").textContent = "";
    $("canonical").textContent = "";
    err.hidden = false;
    err.dataset.line = e.line ?? "";
    err.dataset.column = e.column ?? "";
    err.textContent = e.line != null
      ? `line ${e.line}, column ${e.column}: ${e.message}` +
        (e.expected && e.expected.length ? `\nexpected one of: ${e.expected.join(", ")}` : "")
      : e.message;
    if (e.line != null) showMarker(text, e.line, e.column);
    else $("backdrop").textContent = "";
    return;
  }
  err.hidden = true;
  $("backdrop").textContent = "";
  $("dof").textContent = `${res.dof} DOF`;
  $("canonical").innerHTML = "";
  katex.render(res.latex, $("canonical"), { throwOnError: false });
  $("canonical").dataset.canonical = res.canonical;
  applyTerms(text, res.terms);
  await refreshModel();
}

// ---------- bindings and catalog ----------
function typesOfKind(kind) {
  return state.types.filter((t) => kind === "N" || t.kind === kind);
}
function applyTerms(text, terms) {
  const modules = {};
  for (const t of terms) {
    const known = state.bindings[t.name];
    const kindOf = known && known.type ? state.types.find((mt) => mt.name === known.type) : null;
    if (known && (!kindOf || t.kind === "N" || kindOf.kind === t.kind)) modules[t.name] = known;
    else {
      const choices = typesOfKind(t.kind);
      modules[t.name] = choices.length ? { type: choices[0].name } : { kind: t.kind };
      state.bindings[t.name] = modules[t.name];
    }
  }
  state.robot = { ...state.robot, expression: text, modules };
  renderBindings(terms);
}
function renderBindings(terms) {
  const body = $("bindings").querySelector("tbody");
  body.innerHTML = "";
  for (const t of terms) {
    const b = state.robot.modules[t.name];
    const tr = document.createElement("tr");
    const select = document.createElement("select");
    select.dataset.instance = t.name;
    for (const mt of typesOfKind(t.kind)) {
      const o = document.createElement("option");
      o.value = mt.name;
      o.textContent = `${mt.name} (${mt.kind})`;
      select.appendChild(o);
    }
    select.value = b.type || "";
    select.addEventListener("change", () => {
      state.robot.modules[t.name] = { ...state.robot.modules[t.name], type: select.value };
      state.bindings[t.name] = state.robot.modules[t.name];
      refreshModel();
    });
    tr.innerHTML = `<td>${escapeHtml(t.name)}</td><td></td><td>${b.dh ? "explicit D-H" : ""}</td>`;
    tr.children[1].appendChild(select);
    body.appendChild(tr);
  }
}
function renderCatalog() {
  const body = $("catalog").querySelector("tbody");
  body.innerHTML = "";
  for (const t of state.types) {
    const rated = t.rated_torque_Nm != null ? `${t.rated_torque_Nm} N·m`
      : t.rated_force_N != null ? `${t.rated_force_N} N` : "–";
    const tr = document.createElement("tr");
    tr.innerHTML = `<td>${escapeHtml(t.name)}</td><td>${t.kind}</td>` +
      `<td>${t.envelope.join("×")} ${t.length_unit}</td><td>${t.mass_kg}</td><td>${rated}</td>` +
      `<td>${t.builtin ? "built-in" : "user"}</td>`;
    body.appendChild(tr);
  }
}

// ---------- model: sliders, D-H table ----------
let modelSeq = 0;
async function refreshModel() {
  const seq = ++modelSeq;
  let model;
  try {
    model = await call("/api/model", { robot: state.robot });
  } catch (e) {
    if (seq === modelSeq) status(e.message, true);
    return;
  }
  if (seq !== modelSeq) return;
  status(`${model.name}: ${model.canonical}, ${model.dof} DOF, lengths in ${model.length_unit}`);
  const same = state.model && state.model.joints.map((j) => j.name).join() ===
    model.joints.map((j) => j.name).join();
  state.model = model;
  state.unit = model.length_unit;
  if (!same) {
    state.q = model.joints.map((j) => Math.min(Math.max(0, j.lower), j.upper));
    framed = false;
  }
  renderSliders();
  renderDH();
  $("symbolic").innerHTML = "";
  await refreshScene();
  refreshTorque();
}
function renderSliders() {
  const box = $("sliders");
  box.innerHTML = "";
  state.model.joints.forEach((j, i) => {
    const row = document.createElement("div");
    row.className = "slider";
    const unit = j.kind === "R" ? "rad" : state.unit;
    row.innerHTML = `<label>${escapeHtml(j.name)}</label>` +
      `<input type="range" min="${j.lower}" max="${j.upper}" step="any" data-joint="${i}">` +
      `<span class="value"></span><span class="range">[${fmt(j.lower, 2)}, ${fmt(j.upper, 2)}] ${unit}</span>`;
    const input = row.querySelector("input");
    input.step = String((j.upper - j.lower) / 1000);
    input.value = String(state.q[i]);
    row.querySelector(".value").textContent = fmt(state.q[i]);
    input.addEventListener("input", () => {
      state.q[i] = Number(input.value);
      row.querySelector(".value").textContent = fmt(state.q[i]);
      refreshScene();
      scheduleTorque();
    });
    box.appendChild(row);
  });
}
function setSliders(q) {
  state.q = q.slice();
  document.querySelectorAll("#sliders input").forEach((input, i) => {
    input.value = String(q[i]);
    input.parentElement.querySelector(".value").textContent = fmt(q[i]);
  });
}
function renderDH() {
  const box = $("dh");
  box.innerHTML = "";
  for (const [ee, table] of Object.entries(state.model.dh)) {
    const t = document.createElement("table");
    t.className = "dh";
    t.dataset.endEffector = ee;
    let html = `<caption>${escapeHtml(ee)} (α, θ rad; a, d ${table.length_unit})</caption>` +
      "<tr><th>i</th><th>joint</th><th>α<sub>i−1</sub></th><th>a<sub>i−1</sub></th><th>d<sub>i</sub></th><th>θ<sub>i</sub></th></tr>";
    for (const r of table.rows) {
      html += `<tr><td>${r.i}</td><td>${r.joint ?? ""}</td><td>${fmt(r.alpha, 4)}</td><td>${fmt(r.a, 3)}</td>` +
        `<td>${fmt(r.d, 3)}</td><td>${fmt(r.theta, 4)}</td></tr>`;
    }
    t.innerHTML = html;
    box.appendChild(t);
  }
}

// ---------- 3D view ----------
const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
const scene3 = new THREE.Scene();
scene3.background = new THREE.Color(0xf4f5f7);
const camera = new THREE.PerspectiveCamera(40, 1, 1, 1e6);
camera.up.set(0, 0, 1);
let controls = null;
let dragger = null;
const robotGroup = new THREE.Group();
const target = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12),
  new THREE.MeshBasicMaterial({ color: 0xffcc00 }));
let framed = false;

function initView() {
  const view = $("view");
  view.appendChild(renderer.domElement);
  scene3.add(new THREE.AmbientLight(0xffffff, 0.6));
  const sun = new THREE.DirectionalLight(0xffffff, 1.2);
  sun.position.set(1, -2, 3);
  scene3.add(sun, robotGroup, target);
  controls = new OrbitControls(camera, renderer.domElement);
  dragger = new TransformControls(camera, renderer.domElement);
  dragger.attach(target);
  dragger.setSize(0.6);
  dragger.addEventListener("dragging-changed", (e) => { controls.enabled = !e.value; });
  dragger.addEventListener("objectChange", () => {
    $("ik-x").value = fmt(target.position.x);
    $("ik-y").value = fmt(target.position.y);
    $("ik-z").value = fmt(target.position.z);
  });
  scene3.add(dragger.getHelper ? dragger.getHelper() : dragger);
  const resize = () => {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
  };
  new ResizeObserver(resize).observe(view);
  resize();
  renderer.setAnimationLoop(() => { controls.update(); renderer.render(scene3, camera); });
}
const v3 = (p) => new THREE.Vector3(p[0], p[1], p[2]);
const colour = (c) => new THREE.Color(c[0], c[1], c[2]);
function rod(a, b, radius, col) {
  const dir = new THREE.Vector3().subVectors(b, a);
  const len = dir.length();
  if (len < 1e-9) return null;
  const mesh = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, len, 12),
    new THREE.MeshLambertMaterial({ color: col }));
  mesh.position.copy(a).addScaledVector(dir, 0.5);
  mesh.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir.normalize());
  return mesh;
}
function line(points, col, dashed = false) {
  const g = new THREE.BufferGeometry().setFromPoints(points);
  const m = dashed ? new THREE.LineDashedMaterial({ color: col, dashSize: state.scale * 0.01, gapSize: state.scale * 0.006 })
    : new THREE.LineBasicMaterial({ color: col });
  const l = new THREE.Line(g, m);
  if (dashed) l.computeLineDistances();
  return l;
}
function label(text, at, scale) {
  const canvas = document.createElement("canvas");
  canvas.width = 128; canvas.height = 64;
  const ctx = canvas.getContext("2d");
  ctx.font = "bold 40px sans-serif";
  ctx.fillStyle = "#111";
  ctx.textAlign = "center"; ctx.textBaseline = "middle";
  ctx.fillText(text, 64, 32);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({
    map: new THREE.CanvasTexture(canvas), depthTest: false, transparent: true }));
  sprite.position.copy(at).add(new THREE.Vector3(scale * 0.04, 0, scale * 0.03));
  sprite.scale.set(scale * 0.08, scale * 0.04, 1);
  return sprite;
}
function drawScene(s) {
  robotGroup.clear();
  state.scale = s.scale;
  // module boxes: the faces (quads) of robot_scene
  const pos = [], cols = [];
  for (const p of s.polygons) {
    const c = p.corners;
    for (const k of [0, 1, 2, 0, 2, 3]) { pos.push(...c[k]); cols.push(...p.colour); }
  }
  if (pos.length) {
    const g = new THREE.BufferGeometry();
    g.setAttribute("position", new THREE.Float32BufferAttribute(pos, 3));
    g.setAttribute("color", new THREE.Float32BufferAttribute(cols, 3));
    g.computeVertexNormals();
    robotGroup.add(new THREE.Mesh(g, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide })));
    robotGroup.add(new THREE.LineSegments(new THREE.EdgesGeometry(g), new THREE.LineBasicMaterial({ color: 0x222222 })));
  }
  for (const st of s.sticks) {
    for (let i = 0; i + 1 < st.points.length; i++) {
      const r = rod(v3(st.points[i]), v3(st.points[i + 1]), s.scale * 0.008, colour(st.colour));
      if (r) robotGroup.add(r);
    }
  }
  for (const c of s.cylinders) {
    const centre = v3(c.centre), axis = v3(c.axis);
    const r = rod(centre.clone().addScaledVector(axis, -c.half_length),
      centre.clone().addScaledVector(axis, c.half_length), c.radius, colour(c.colour));
    if (r) robotGroup.add(r);
  }
  for (const a of s.axes) robotGroup.add(line([v3(a[0]), v3(a[1])], 0x000000, true));
  const L = s.scale * 0.07;
  for (const F of s.frames) {
    const o = v3([F[0][3], F[1][3], F[2][3]]);
    [0xd62728, 0x2ca02c, 0x1f77b4].forEach((col, i) => {
      robotGroup.add(line([o, o.clone().add(v3([F[0][i], F[1][i], F[2][i]]).multiplyScalar(L))], col));
    });
  }
  for (const t of s.tools) robotGroup.add(line([v3(t[0]), v3(t[1])], 0x333333));
  for (const l of s.labels) robotGroup.add(label(l.text.replace(/[$^{}_]/g, ""), v3(l.position), s.scale));
  target.scale.setScalar(s.scale * 0.015);
  if (!framed) {
    const box = new THREE.Box3().setFromObject(robotGroup);
    const centre = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length();
    camera.position.copy(centre).add(new THREE.Vector3(1.1, -1.6, 0.8).multiplyScalar(size * 0.5));
    camera.near = size / 1000; camera.far = size * 100;
    camera.updateProjectionMatrix();
    controls.target.copy(centre);
    framed = true;
  }
}
let sceneBusy = false, sceneAgain = false;
async function refreshScene() {
  if (sceneBusy) { sceneAgain = true; return; }
  sceneBusy = true;
  try {
    const s = await call("/api/scene", { robot: state.robot, q: state.q });
    drawScene(s);
    showTool(s.tool, s.q);
  } catch (e) {
    status(e.message, true);
  } finally {
    sceneBusy = false;
    if (sceneAgain) { sceneAgain = false; refreshScene(); }
  }
}
function showTool(tools, q) {
  const [name, tool] = Object.entries(tools)[0];
  const el = $("tool-xyz");
  el.dataset.xyz = JSON.stringify(tool.xyz);
  el.dataset.q = JSON.stringify(q);
  el.textContent = `${name} at x ${fmt(tool.xyz[0])}, y ${fmt(tool.xyz[1])}, z ${fmt(tool.xyz[2])} ${state.unit}`;
  $("tool-rpy").textContent = `rpy ${tool.rpy.map((v) => fmt(v, 4)).join(", ")} rad`;
  state.tool = tool;
}

// ---------- joint-level check ----------
const torqueTimer = { id: null };
function scheduleTorque() { later(torqueTimer, refreshTorque, 150); }
async function refreshTorque() {
  const mass = Number($("payload").value);
  let r;
  try {
    r = await call("/api/torque", { robot: state.robot, q: state.q, payload_kg: mass });
  } catch (e) {
    $("torque").textContent = e.message;
    return;
  }
  let html = `<table id="torque-table"><tr><th>joint</th><th>torque</th><th>rated</th><th>peak</th><th>status</th></tr>`;
  for (const j of r.joints) {
    const bad = j.status === "over rated" || j.status === "over peak";
    html += `<tr class="${bad ? "fail" : ""}" data-status="${j.status}"><td>${escapeHtml(j.name)}</td>` +
      `<td>${fmt(j.torque, 2)} ${j.unit}</td><td>${j.rated ?? "?"}</td><td>${j.peak ?? "?"}</td><td>${bad ? "✗ " : ""}${j.status}</td></tr>`;
  }
  html += `</table><p>${r.ok ? "all joints within their rated torque" : `over rated: ${r.failing.join(", ")}`}</p>`;
  $("torque").innerHTML = html;
}

// ---------- IK ----------
function targetFromTool() {
  if (!state.tool) return;
  const t = state.tool;
  ["x", "y", "z"].forEach((k, i) => { $(`ik-${k}`).value = fmt(t.xyz[i]); });
  ["roll", "pitch", "yaw"].forEach((k, i) => { $(`ik-${k}`).value = fmt(t.rpy[i], 5); });
  placeTarget();
}
function placeTarget() {
  target.position.set(Number($("ik-x").value), Number($("ik-y").value), Number($("ik-z").value));
}
async function solveIK() {
  const xyz = ["x", "y", "z"].map((k) => Number($(`ik-${k}`).value));
  const rpy = ["roll", "pitch", "yaw"].map((k) => Number($(`ik-${k}`).value));
  const out = $("ik-result");
  delete out.dataset.success;
  out.textContent = "solving…";
  out.className = "";
  try {
    const r = await call("/api/ik", { robot: state.robot, target: { xyz, rpy }, q0: state.q });
    out.dataset.success = String(r.success);
    out.className = r.success ? "ok" : "bad";
    out.textContent = (r.success ? "solved" : `not solved (${r.reason})`) +
      `: position error ${r.err_pos.toExponential(2)} ${state.unit}, rotation error ` +
      `${r.err_rot.toExponential(2)} rad, ${r.iterations} iterations, ${r.restarts} restarts`;
    if (r.success) { setSliders(r.q); await refreshScene(); refreshTorque(); }
  } catch (e) {
    out.dataset.success = "false";
    out.className = "bad";
    out.textContent = e.message;
  }
}

// ---------- symbolic model and downloads ----------
async function showSymbolic() {
  const box = $("symbolic");
  box.textContent = "computing…";
  try {
    const r = await call("/api/symbolic", { robot: state.robot });
    box.innerHTML = "";
    for (const eq of r.equations) {
      const div = document.createElement("div");
      div.className = "equation";
      katex.render(`${eq.name} = ${eq.latex}`, div, { displayMode: true, throwOnError: false });
      box.appendChild(div);
    }
  } catch (e) {
    box.textContent = e.message;
  }
}
async function download(fmtName) {
  const res = await fetch(`/api/export/${fmtName}`, {
    method: "POST", headers: { "content-type": "application/json" },
    body: JSON.stringify({ robot: state.robot }),
  });
  if (!res.ok) { status((await res.json()).error.message, true); return; }
  const name = /filename="([^"]+)"/.exec(res.headers.get("content-disposition") || "")?.[1] || fmtName;
  const a = document.createElement("a");
  a.href = URL.createObjectURL(await res.blob());
  a.download = name;
  a.click();
  URL.revokeObjectURL(a.href);
}

// ---------- start ----------
async function start() {
  initView();
  const [init, cat] = await Promise.all([call("/api/initial"), call("/api/catalog")]);
  state.robot = init.robot;
  state.bindings = { ...(init.robot.modules || {}) };
  state.types = cat.types;
  renderCatalog();
  $("expr").value = state.robot.expression || "";
  $("expr").maxLength = init.limits.expression_chars;
  $("expr").addEventListener("input", () => {
    $("backdrop").textContent = "";
    later(parseTimer, onExpression, 120);
  });
  $("expr").addEventListener("scroll", () => { $("backdrop").scrollTop = $("expr").scrollTop; });
  $("payload").addEventListener("input", scheduleTorque);
  $("ik-current").addEventListener("click", targetFromTool);
  $("ik-solve").addEventListener("click", solveIK);
  ["x", "y", "z"].forEach((k) => $(`ik-${k}`).addEventListener("input", placeTarget));
  $("sym-show").addEventListener("click", showSymbolic);
  document.querySelectorAll("#downloads button").forEach((b) =>
    b.addEventListener("click", () => download(b.dataset.fmt)));
  await onExpression();
  targetFromTool();
  document.body.dataset.ready = "true";
}
start().catch((e) => status(e.message, true));
