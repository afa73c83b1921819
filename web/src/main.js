// The acdm web configurator: one page over the JSON endpoints of `acdm serve`.
// Every number shown comes from the server (the library); this file keeps the state
// (the robot being edited, the last valid one, undo history) and draws.
import katex from "katex";
import "katex/dist/katex.min.css";
import "./style.css";
import { busy, call, later, Refused } from "./api.js";
import {
  angleFromShown, angleText, angleValue, canonicalHtml, escapeHtml, jointFromShown, lengthText, units,
} from "./format.js";
import { colourFunction } from "./colours.js";
import { History } from "./history.js";
import { hideSolutions, markShown, showSolutions } from "./ik-picker.js";
import { Palette, renderParts } from "./palette.js";
import { decodeShare, encodeShare } from "./share.js";
import {
  collisionText, describe, parseNumber, poseText, renderBindings, renderCatalog, renderDH, renderLegend, renderSliders,
  renderTorque, setSliders,
} from "./panels.js";
import { twoFingerOrbit } from "./touch-orbit.js";
import { View } from "./view3d.js";

const $ = (id) => document.getElementById(id);
const copy = (x) => JSON.parse(JSON.stringify(x));

const state = {
  robot: null,      // the robot shown (last valid), a robot-file mapping
  loaded: null,     // the robot as loaded (example, file, start): reset and the diff
  history: new History(),  // committed edits: undo and redo
  bindings: {},     // bindings seen since the robot was loaded, by instance name
  types: [],
  model: null,
  scene: null,
  meshes: {},
  q: [],
  qFull: null,      // a closed chain's full joint vector (its assembly)
  qStart: null,     // the pose a loaded robot is shown at first
  ee: null,
  mode: 0,
  stale: false,
  example: "",      // the example loaded last (the menu's committed value)
  geometry: null,   // the shapes of /api/geometry for state.robot (servers that offer it)
  colourOf: null,   // the colours of the robot's module types
};
// What the server offers beyond the v2 endpoints (read from its OpenAPI schema at start).
const caps = { geometry: false, orientation: false, floor: false, solutions: false };
let view = null;
let palette = null;

function status(text, bad = false) {
  const s = $("status");
  s.textContent = text;
  s.className = bad ? "bad" : "";
}

function message(e) {
  if (e instanceof Refused) return e.message;
  return `something went wrong on this page (${e && e.message ? e.message : e})`;
}

// ---------- not current: a parse or binding error keeps the last valid robot ----------
function setStale(reason) {
  state.stale = Boolean(reason);
  document.body.classList.toggle("stale", state.stale);
  const banner = $("stale");
  banner.hidden = !state.stale;
  if (state.stale) {
    banner.textContent = `Not current: the view and the tables show the last valid robot ` +
      `(${state.model ? state.model.canonical : "none"}) because ${reason}.`;
  }
}

function showError(text, where = null) {
  const err = $("parse-error");
  err.textContent = text;
  $("expr").setAttribute("aria-invalid", text ? "true" : "false");
  document.querySelectorAll("#bindings select").forEach((s) => s.removeAttribute("aria-invalid"));
  if (where) {
    const sel = document.getElementById(`bind-${where}`);
    if (sel) sel.setAttribute("aria-invalid", "true");
  }
}

// ---------- expression editor with live parsing ----------
const parseTimer = { id: null };
let parseSeq = 0;
function showMarker(text, line, column) {
  const lines = text.split("\n");
  let html = "";
  lines.forEach((l, i) => {
    if (i + 1 === line) {
      const c = Math.max(0, column - 1);
      const ch = l.slice(c, c + 1) || " ";
      html += escapeHtml(l.slice(0, c)) +
        `<mark id="error-mark" data-line="${line}" data-column="${column}">${escapeHtml(ch)}</mark>` + escapeHtml(l.slice(c + 1));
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
    status(message(e), true);
    return;
  }
  if (seq !== parseSeq) return;
  const err = $("parse-error");
  if (!res.ok) {
    const e = res.error;
    err.dataset.line = e.line ?? "";
    err.dataset.column = e.column ?? "";
    showError(e.line != null ? `line ${e.line}, column ${e.column}: ${e.message}` +
      (e.expected && e.expected.length ? `\nexpected one of: ${e.expected.join(", ")}` : "") : e.message);
    if (e.line != null) showMarker(text, e.line, e.column); else $("backdrop").textContent = "";
    setStale("the expression has an error");
    return;
  }
  $("backdrop").textContent = "";
  const modules = {};
  for (const t of res.terms) {
    const known = state.bindings[t.name];
    const type = known && known.type ? state.types.find((mt) => mt.name === known.type) : null;
    if (known && (!type || t.kind === "N" || type.kind === t.kind)) modules[t.name] = known;
    else {
      const choices = state.types.filter((mt) => t.kind === "N" || mt.kind === t.kind);
      modules[t.name] = choices.length ? { type: choices[0].name } : { kind: t.kind };
      state.bindings[t.name] = modules[t.name];
    }
  }
  state.terms = res.terms;
  if (await tryRobot({ ...state.robot, expression: text, modules }, { parsed: res })) scheduleCommit();
}

// ---------- undo: one step per committed edit ----------
// Typing commits when it pauses for a second or the editor loses focus; a binding, an
// undo, a reset commits at once; loading a robot starts a new history.
const commitTimer = { id: null };
function scheduleCommit() {
  if (commitTimer.id !== null) clearTimeout(commitTimer.id);
  commitTimer.id = setTimeout(commit, 1000);
}
function commit() {
  if (commitTimer.id !== null) { clearTimeout(commitTimer.id); commitTimer.id = null; }
  if (state.robot) state.history.commit(state.robot);
  updateButtons();
}

// ---------- a robot change: checked by the server, then shown (or refused) ----------
let modelSeq = 0;
async function tryRobot(robot, { parsed = null, q = null } = {}) {
  const seq = ++modelSeq;
  let model;
  try {
    model = await call("/api/model", { robot });
  } catch (e) {
    if (seq !== modelSeq) return false;
    const where = e.error && e.error.key_path && e.error.key_path[0] === "modules" ? e.error.key_path[1] : null;
    showError(message(e), where);
    setStale("the robot cannot be built");
    if (parsed) renderBindings(parsed.terms, robot.modules, state.types, onBinding, setHot);
    return false;
  }
  if (seq !== modelSeq) return false;
  $("edits").textContent = (model.edits || []).length ? `Also changed with this edit: ${model.edits.join("; ")}.` : "";
  const changed = !state.robot || JSON.stringify(state.robot) !== JSON.stringify(robot);
  state.robot = robot;
  if (changed) state.geometry = null;
  showError("");
  setStale("");
  if (parsed) state.terms = parsed.terms;
  await showModel(model, q);
  updateButtons();
  return true;
}

// A palette tap: the expression grew by one term, bound to the type chosen; one undo step.
async function onPaletteAdd(text, name, type) {
  state.bindings[name] = { type };
  $("backdrop").textContent = "";
  busy(1);
  try {
    await onExpression();
    commit();
  } finally {
    busy(-1);
  }
}

// The share link: the robot and its joint values in the URL's fragment (share.js).
async function share() {
  if (!state.robot) return;
  const note = $("share-note");
  const fragment = await encodeShare(state.robot, state.q);
  history.replaceState(null, "", `#${fragment}`);
  $("share-box").hidden = false;
  $("share-url").value = location.href;
  try {
    await navigator.clipboard.writeText(location.href);
    note.textContent = "copied; the address bar holds it too";
  } catch (e) {
    note.textContent = "the address bar holds it; copy it from there or from this field";
  }
  $("share-url").select();
}

function onBinding(name, type) {
  const modules = { ...state.robot.modules };
  modules[name] = { ...modules[name], type };
  if (!type) delete modules[name].type;
  state.bindings[name] = modules[name];
  tryRobot({ ...state.robot, modules }).then((ok) => { if (ok) commit(); });
}

function updateButtons() {
  $("undo").disabled = !state.history.canUndo(state.robot);
  $("redo").disabled = !state.history.canRedo();
  $("reset").disabled = !state.loaded || JSON.stringify(state.loaded) === JSON.stringify(state.robot);
  const edited = state.loaded && JSON.stringify(state.loaded) !== JSON.stringify(state.robot);
  $("diff-summary").textContent = edited
    ? "The robot differs from the one loaded: show the build plan to see how to reassemble it."
    : "This is the robot as loaded. Edit it: the build plan from the loaded robot to the edited one is shown here.";
  $("diff-show").disabled = !edited;
  if (!edited) $("diff-steps").innerHTML = "";
}

// ---------- the model: sliders, tables, closed-chain panel ----------
async function showModel(model, q) {
  const previous = state.model;
  state.model = model;
  units.length = model.length_unit;
  document.querySelectorAll('.unit[data-unit="length"]').forEach((el) => { el.textContent = `(${model.length_unit})`; });
  const closed = model.kind === "closed chain";
  status(`${model.name}: ${model.instances.length} modules, ${closed ? `mobility ${model.mobility.mobility}, ${model.dof} actuated`
    : `${model.dof} DOF`}, lengths in ${model.length_unit}`);
  $("dof").textContent = closed ? `mobility ${model.mobility.mobility}` : `${model.dof} DOF`;
  $("canonical").innerHTML = canonicalHtml(model.canonical);
  $("canonical").dataset.canonical = model.canonical;
  for (const span of document.querySelectorAll("#canonical .term")) {
    span.addEventListener("pointerenter", () => setHot(span.dataset.term));
    span.addEventListener("pointerleave", () => setHot(null));
  }
  const terms = state.terms || model.instances.map((i) => ({ name: i.name, kind: i.kind }));
  renderBindings(terms, state.robot.modules, state.types, onBinding, setHot);
  renderParts(model, state.types);
  palette.markFit();
  const sameJoints = previous && previous.kind === model.kind &&
    previous.joints.map((j) => j.name).join() === model.joints.map((j) => j.name).join();
  if (q && q.length === model.joints.length) state.q = q.slice();
  else if (!sameJoints) {
    state.q = closed ? model.home.q_actuated.slice() : model.joints.map((j) => Math.min(Math.max(0, j.lower), j.upper));
    view.fresh = true;
  }
  if (closed && (!sameJoints || !state.qFull || state.qFull.length !== model.all_joints.length)) {
    state.qFull = model.home.q.slice();
    state.mode = 0;
  }
  if (!closed) state.qFull = null;
  // end effector menu
  const ee = $("ee");
  const ees = model.end_effectors;
  if (!ees.includes(state.ee)) state.ee = ees[0];
  ee.innerHTML = ees.map((n) => `<option value="${escapeHtml(n)}">${escapeHtml(n)}</option>`).join("");
  ee.value = state.ee;
  ee.disabled = ees.length < 2;
  $("joints-title").textContent = closed ? "Actuated joints" : "Joints";
  renderSliders(model.joints, state.q, onSlider, setHot);
  renderDH(model, state.ee);
  $("dh-note").hidden = closed;
  $("closed").hidden = !closed;
  $("torque-box").hidden = closed;
  $("downloads").querySelector('[data-fmt="urdf"]').disabled = closed;
  $("downloads").querySelector('[data-fmt="urdf"]').title = closed ? "URDF holds kinematic trees only; a closed chain exports to MJCF" : "";
  if (closed) showMobility(model);
  if (!sameJoints) $("ik-orientation").value = !closed && model.dof < 6 ? "ignore" : "full";
  if (!sameJoints || previous.canonical !== model.canonical) hideSolutions();
  $("symbolic").innerHTML = "";
  $("sym-status").textContent = "";
  $("sym-show").innerHTML = closed ? "Show the loop equations" : "Show A<sub>i</sub> and T";
  await refreshScene();
  if (!closed) refreshTorque();
}

function showMobility(model) {
  const m = model.mobility;
  const rank = m.rank ? `rank of the constraint Jacobian: ${m.rank.mobility}` : "rank: no assembly found";
  // the server's own sentence (v3) where the two counts differ: it says why
  const disagree = m.line && m.grubler && m.grubler.mobility !== m.mobility;
  $("mobility").textContent = `Mobility ${m.mobility} — Grübler–Kutzbach: ${m.grubler.formula}; ${rank}.` +
    (disagree ? ` ${m.line}` : "");
  $("mobility").title = m.note;
}

// ---------- 3D scene: one request at a time, the latest joint values win ----------
// perf: the joint inputs not yet drawn; each one's time from the input to the frame that
// shows it is a performance measure "acdm:slider-redraw" (read by the browser tests).
const perf = { seq: 0, inputs: [], drawn: 0 };
let sceneBusy = false, sceneAgain = null;
const busyTimer = { id: null, poll: null };

function viewState(text, { bad = false, busy: working = false, retry = false } = {}) {
  const box = $("view-state");
  box.hidden = !text;
  $("view-state-text").textContent = text;
  box.className = `view-state${bad ? " bad" : ""}${working ? " busy" : ""}`;
  box.dataset.state = bad ? "failed" : working ? "busy" : "";
  $("view-retry").hidden = !retry;
}

function startBusy() {
  $("view").setAttribute("aria-busy", "true");
  if (busyTimer.id !== null) return;
  busyTimer.id = setTimeout(() => {
    if ($("view-state").dataset.state !== "failed") viewState("updating the view…", { busy: true });
    busyTimer.poll = setInterval(showKernels, 1000);
  }, 250);
}

function stopBusy() {
  $("view").removeAttribute("aria-busy");
  clearTimeout(busyTimer.id);
  clearInterval(busyTimer.poll);
  busyTimer.id = null;
  busyTimer.poll = null;
  if ($("view-state").dataset.state === "busy") viewState("");
}

// A slow first answer: the server may be compiling its kernels (a cold start) – say so.
async function showKernels() {
  try {
    const res = await fetch("/api/status");
    const k = res.ok ? (await res.json()).kernels : null;
    if (k && k.state === "compiling" && $("view-state").dataset.state === "busy") {
      viewState(`updating the view… (the server is compiling its kernels, ${k.done} of ${k.total} done, ` +
        `${Math.round(k.elapsed)} s of about ${Math.round(k.expected)} s; answers meanwhile come from numpy)`, { busy: true });
    }
  } catch (e) { /* the status is a courtesy: the scene request reports its own failure */ }
}

function sceneFailed(text) {
  $("view-panel").dataset.current = "false";
  viewState(`Not current: the view shows the robot before the last change, because ${text}.`, { bad: true, retry: true });
}

function sceneCurrent() {
  $("view-panel").dataset.current = "true";
  if ($("view-state").dataset.state === "failed") viewState("");
}

// The shapes of the robot once (servers with /api/geometry), with their meshes fetched
// once each (cacheable GETs); then each scene request asks for the poses only.
async function geometryOf(robot) {
  if (!caps.geometry) return null;
  if (state.geometry && state.geometry.robot === robot) return state.geometry;
  const g = await call("/api/geometry", { robot });
  const ids = Object.keys(g.meshes || {}).filter((id) => !state.meshes[id]);
  const got = await Promise.all(ids.map((id) => call(g.meshes[id])));
  ids.forEach((id, k) => { state.meshes[id] = got[k]; });
  state.geometry = { robot, shapes: g.shapes, floor: Boolean(g.floor) };
  return state.geometry;
}

async function refreshScene(options = {}) {
  if (sceneBusy) { sceneAgain = { ...(sceneAgain || {}), ...options }; return; }
  sceneBusy = true;
  const robot = state.robot;
  const closed = state.model.kind === "closed chain";
  const covered = perf.seq;
  const t0 = performance.now();
  startBusy();
  try {
    const geometry = await geometryOf(robot);
    const body = { robot, q: state.q };
    if (geometry) body.poses_only = true;
    if (caps.floor && $("check-floor").checked) body.floor = true;
    if (closed) Object.assign(body, { q_full: state.qFull, search: Boolean(options.search), mode: options.mode ?? null });
    const s = await call("/api/scene", body);
    if (robot !== state.robot) return;
    const t1 = performance.now();
    if (geometry) s.shapes = geometry.shapes.map((sh, k) => ({ ...sh, pose: s.shape_poses[k] }));
    else if ((s.shapes || []).some((sh) => sh.mesh && !state.meshes[sh.mesh])) {
      state.meshes = { ...state.meshes, ...(await call("/api/meshes", { robot })).meshes };
    }
    if (closed) takeAssembly(s);
    state.scene = s;
    if (!state.colourOf || state.colourOf.model !== state.model) {
      state.colourOf = colourFunction(s, state.model, state.types.map((t) => t.name));
      state.colourOf.model = state.model;
    }
    const how = view.draw(s, state.meshes, state.colourOf);
    performance.measure(`acdm:scene-request`, { start: t0, end: t1 });
    performance.measure(`acdm:scene-draw-${how}`, { start: t1, end: performance.now() });
    perf.drawn = Math.max(perf.drawn, covered);
    showTool(s);
    renderLegend(s, state.model, state.colourOf);
    const clash = collisionText(s.collisions);
    const unchecked = s.collisions && s.collisions.checked === false;
    $("collisions").textContent = clash ? `In collision: ${clash} (outlined in red)`
      : unchecked ? `Collisions not checked${s.collisions.reason ? ` (${s.collisions.reason})` : " for this robot"}.` : "";
    $("collisions").className = clash ? "bad" : "";
    $("description").textContent = describe(state.model, s, state.ee);
    sceneCurrent();
  } catch (e) {
    if (robot === state.robot) sceneFailed(message(e));
  } finally {
    sceneBusy = false;
    stopBusy();
    if (sceneAgain) { const again = sceneAgain; sceneAgain = null; refreshScene(again); }
  }
}

function rendered() {
  const now = performance.now();
  while (perf.inputs.length && perf.inputs[0].seq <= perf.drawn) {
    performance.measure("acdm:slider-redraw", { start: perf.inputs.shift().t, end: now });
  }
}

function takeAssembly(s) {
  const a = s.assembly;
  const out = $("assembly");
  if (!a.success) {
    out.textContent = `cannot be assembled at these values (${a.reason}); the last assembly is kept`;
    out.className = "bad";
    const idx = state.model.actuated.map((n) => state.model.all_joints.indexOf(n));
    state.q = idx.map((k) => a.q[k]);
    setSliders(state.model.joints, state.q);
    return;
  }
  state.qFull = a.q;
  state.q = s.q;
  out.textContent = `assembled (${a.modes.length} assembly mode${a.modes.length === 1 ? "" : "s"} found)`;
  out.className = "";
  const select = $("mode");
  select.innerHTML = a.modes.map((m, k) => `<option value="${k}">${m.name ? escapeHtml(m.name)
    : `${k + 1}: platform at (${m.platform.xyz.map(lengthText).join(", ")}) ${units.length}`}</option>`).join("");
  select.value = String(a.mode ?? 0);
}

function showTool(s) {
  const tool = s.tool[state.ee] || Object.values(s.tool)[0];
  const el = $("tool");
  el.dataset.xyz = JSON.stringify(tool.xyz);
  el.dataset.q = JSON.stringify(s.q);
  el.dataset.endEffector = state.ee;
  el.textContent = poseText(state.ee, tool);
  el.title = `x y z ${tool.xyz.join(", ")}; roll pitch yaw (rad) ${tool.rpy.join(", ")}`;
  state.tool = tool;
}

// Joint input: the values taken at once, the scene asked for once per frame (the request
// in flight first; refreshScene keeps only the latest values that wait).
let sliderFrame = 0;
function onSlider(i, v) {
  state.q[i] = v;
  markShown(state.q);
  perf.inputs.push({ seq: ++perf.seq, t: performance.now() });
  if (sliderFrame) return;
  busy(1);
  sliderFrame = requestAnimationFrame(() => { sliderFrame = 0; busy(-1); refreshScene(); scheduleTorque(); });
}

// ---------- hover: a term, its binding row, its slider, its label and its shapes ----------
function setHot(name) {
  view.highlight(name);
  document.querySelectorAll("[data-instance], .term").forEach((el) => {
    const key = el.dataset.instance ?? el.dataset.term;
    if (el.tagName === "DIV" && el.classList.contains("label3d")) return;
    el.classList.toggle("hot", name !== null && key === name);
  });
}

// ---------- joint-level check ----------
const torqueTimer = { id: null };
function scheduleTorque() { if (state.model.kind !== "closed chain") later(torqueTimer, refreshTorque, 150); }
async function refreshTorque() {
  const mass = Number($("payload").value);
  const payload = $("payload");
  if (!Number.isFinite(mass) || mass < 0) {
    payload.setAttribute("aria-invalid", "true");
    $("torque").textContent = "the payload must be a mass of 0 kg or more";
    return;
  }
  payload.removeAttribute("aria-invalid");
  try {
    renderTorque(await call("/api/torque", { robot: state.robot, q: state.q, payload_kg: mass, end_effector: state.ee }));
  } catch (e) {
    $("torque").textContent = message(e);
  }
}

// ---------- IK ----------
const IK = ["x", "y", "z", "roll", "pitch", "yaw"];
function targetFromTool() {
  if (!state.tool) return;
  const t = state.tool;
  // The fields show the pose to display precision and keep the exact value (used while
  // the field is not edited), so that the current pose is a target the robot reaches.
  ["x", "y", "z"].forEach((k, i) => { exact($(`ik-${k}`), lengthText(t.xyz[i]), t.xyz[i]); });
  ["roll", "pitch", "yaw"].forEach((k, i) => { exact($(`ik-${k}`), angleText(t.rpy[i]), t.rpy[i]); });
  IK.forEach((k) => $(`ik-${k}`).removeAttribute("aria-invalid"));
  placeTarget();
}
function exact(el, text, value) {
  el.value = text;
  el.dataset.exact = String(value);
  el.dataset.shown = text;
  el.title = String(value);
}
function ikValues() {
  const bad = [];
  const values = IK.map((k, i) => {
    const el = $(`ik-${k}`);
    const text = el.value.trim();
    const kept = el.dataset.exact !== undefined && el.dataset.shown === el.value;
    const v = kept ? (i < 3 ? Number(el.dataset.exact) : angleValue(Number(el.dataset.exact))) : parseNumber(text);
    const ok = text !== "" && Number.isFinite(v);
    el.setAttribute("aria-invalid", ok ? "false" : "true");
    if (!ok) bad.push(k);
    return v;
  });
  return { values, bad };
}
function placeTarget() {
  const xyz = ["x", "y", "z"].map((k) => parseNumber($(`ik-${k}`).value));
  if (xyz.every(Number.isFinite)) view.placeTarget(xyz);
}
// Every solution of the target just solved (the start: the pose before the solve).
async function listSolutions(request) {
  const box = $("ik-solutions-error");
  box.textContent = "";
  try {
    const data = await call("/api/ik/solutions", request);
    showSolutions(data, pickSolution);
    markShown(state.q);
  } catch (e) {
    hideSolutions();
    box.textContent = `every solution: ${message(e)}`;
  }
}
async function pickSolution(q) {
  state.q = q;
  setSliders(state.model.joints, state.q);
  await refreshScene();
  refreshTorque();
}
let solving = false;
async function solveIK() {
  if (solving) return;  // no double submit
  const out = $("ik-result");
  delete out.dataset.success;
  hideSolutions();
  $("ik-solutions-error").textContent = "";
  const { values, bad } = ikValues();
  if (bad.length) {
    out.dataset.success = "false";
    out.className = "bad";
    out.textContent = `give a number for ${bad.join(", ")}`;
    return;
  }
  const xyz = values.slice(0, 3), rpy = values.slice(3).map(angleFromShown);
  out.textContent = "solving…";
  out.className = "";
  const closed = state.model.kind === "closed chain";
  const button = $("ik-solve");
  solving = true;
  button.setAttribute("aria-disabled", "true");
  button.textContent = "Solving…";
  $("ik").setAttribute("aria-busy", "true");
  try {
    const request = { robot: state.robot, target: { xyz, rpy }, q0: closed ? null : state.q,
      q_full: closed ? state.qFull : null, end_effector: state.ee };
    if (caps.orientation && !closed && $("ik-orientation").value !== "full") request.orientation = $("ik-orientation").value;
    const r = await call("/api/ik", request);
    out.dataset.success = String(r.success);
    out.className = r.success ? "ok" : "bad";
    if (closed) {
      out.textContent = r.success ? `solved: loop and tool error ${r.residual.toExponential(2)}` : `not solved (${r.reason})`;
    } else {
      out.textContent = (r.success ? "solved" : `not solved (${r.reason})`) +
        `: position error ${r.err_pos.toExponential(2)} ${units.length}, rotation error ` +
        `${angleValue(r.err_rot).toExponential(2)} ${units.angle === "deg" ? "°" : "rad"}, ${r.iterations} iterations`;
    }
    if (r.success) {
      state.q = r.q.slice();
      if (closed) state.qFull = r.q_full.slice();
      setSliders(state.model.joints, state.q);
      await refreshScene();
      if (!closed) refreshTorque();
    }
    if (caps.solutions && !closed && ["full", "ignore"].includes(request.orientation || "full")) {
      await listSolutions(request);
    }
  } catch (e) {
    out.dataset.success = "false";
    out.className = "bad";
    out.textContent = message(e);
  } finally {
    solving = false;
    button.removeAttribute("aria-disabled");
    button.textContent = "Solve";
    $("ik").removeAttribute("aria-busy");
  }
}

// ---------- symbolic model: A_i at once, then T with progress and cancel ----------
let symbolicAbort = null;
function equation(box, eq) {
  const div = document.createElement("div");
  div.className = "equation";
  div.tabIndex = 0;
  div.setAttribute("role", "math");
  div.setAttribute("aria-label", `${eq.name.replace(/[{}_]/g, "")} matrix`);
  if (eq.instance) div.dataset.instance = eq.instance;  // the module of this A_i
  katex.render(`${eq.name} = ${eq.latex}`, div, { displayMode: true, throwOnError: false });
  box.appendChild(div);
}
async function showSymbolic() {
  const box = $("symbolic");
  box.innerHTML = "";
  symbolicAbort = new AbortController();
  const signal = symbolicAbort.signal;
  const started = performance.now();
  const progress = $("sym-progress"), cancel = $("sym-cancel"), note = $("sym-status");
  progress.hidden = false; cancel.hidden = false;
  note.textContent = "computing…";
  const tick = setInterval(() => { note.textContent = `computing… ${((performance.now() - started) / 1000).toFixed(1)} s`; }, 250);
  const body = { robot: state.robot, end_effector: state.ee };
  try {
    if (state.model.kind === "closed chain") {
      const r = await call("/api/symbolic", body, { signal });
      r.equations.forEach((eq) => equation(box, eq));
    } else {
      const a = await call("/api/symbolic", { ...body, part: "A" }, { signal });
      a.equations.forEach((eq) => equation(box, eq));
      const t = await call("/api/symbolic", { ...body, part: "T" }, { signal });
      if (t.form === "factored") {
        t.factors.forEach((f) => equation(box, { name: `${f.name} = ${f.product}`, latex: f.latex }));
        equation(box, { name: "T", latex: t.factors.map((f) => f.name).join(" ") });
      } else t.equations.forEach((eq) => equation(box, eq));
    }
    note.textContent = `done in ${((performance.now() - started) / 1000).toFixed(1)} s`;
  } catch (e) {
    note.textContent = e.name === "AbortError" ? "cancelled" : message(e);
  } finally {
    clearInterval(tick);
    progress.hidden = true; cancel.hidden = true;
    symbolicAbort = null;
  }
}

// ---------- downloads, open, examples, undo, reset, diff ----------
async function download(fmtName, where = "downloads-error") {
  const err = $(where);
  try {
    const r = await call(`/api/export/${fmtName}`, { robot: state.robot });
    const name = /filename="([^"]+)"/.exec(r.headers.get("content-disposition") || "")?.[1] || fmtName;
    const a = document.createElement("a");
    a.href = URL.createObjectURL(r.blob || new Blob([r.text], { type: r.headers.get("content-type") || "text/plain" }));
    a.download = name;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
    if (err) err.textContent = "";
    status(`downloaded ${name}`);
  } catch (e) {
    if (err) err.textContent = `${fmtName}: ${message(e)}`;
    else status(message(e), true);
  }
}

async function loadRobot(robot, q = null, label = "") {
  busy(1);
  try {
    const [cat, parsed] = await Promise.all([
      call(`/api/catalog${(robot.catalogs || []).map((c, i) => `${i ? "&" : "?"}catalogs=${encodeURIComponent(c)}`).join("")}`),
      call("/api/parse", { expression: robot.expression || "" })]);
    state.types = cat.types;
    renderCatalog(state.types);
    palette.render();
    state.bindings = copy(robot.modules || {});  // bindings start again with each robot
    state.terms = null;
    state.meshes = {};
    state.ee = null;
    $("expr").value = robot.expression || "";
    $("backdrop").textContent = "";
    view.fresh = true;
    const ok = await tryRobot(copy(robot), { parsed: parsed.ok ? parsed : null, q });
    if (ok) {
      state.loaded = copy(robot);
      state.history.start(state.robot);
      updateButtons();
      targetFromTool();
      if (label) status(`${label}: ${$("status").textContent}`);
    }
  } catch (e) {
    status(message(e), true);
  } finally {
    busy(-1);
  }
}

async function openFile(file) {
  if (!file) return;
  if (file.size > 60000) { status(`${file.name} is ${file.size} bytes; a robot file of at most 60000 is accepted`, true); return; }
  busy(1);  // from now: reading the file comes before the first request
  try {
    const data = await call("/api/open", { text: await file.text(), name: file.name });
    $("example").value = "";
    await loadRobot(data.robot, null, `opened ${file.name}`);
  } catch (e) {
    status(message(e), true);
  } finally {
    busy(-1);
  }
}

async function pickExample(name) {
  if (!name) return;
  try {
    const data = await call(`/api/examples/${encodeURIComponent(name)}`);
    await loadRobot(data.robot, data.q, `example ${name}`);
    state.example = name;
  } catch (e) {
    status(message(e), true);
    $("example").value = state.example;
  }
}

async function restore(robot) {
  $("expr").value = robot.expression;
  state.bindings = { ...state.bindings, ...copy(robot.modules || {}) };
  const parsed = await call("/api/parse", { expression: robot.expression });
  await tryRobot(copy(robot), { parsed: parsed.ok ? parsed : null });
}

async function undo() {
  if (commitTimer.id !== null) { clearTimeout(commitTimer.id); commitTimer.id = null; }
  const robot = state.history.undo(state.robot);
  if (robot) await restore(robot);
  updateButtons();
}

async function redo() {
  commit();
  const robot = state.history.redo();
  if (robot) await restore(robot);
  updateButtons();
}

async function reset() {
  if (!state.loaded) return;
  commit();
  await restore(state.loaded);
  commit();
}

async function showDiff() {
  const list = $("diff-steps");
  list.innerHTML = "";
  try {
    const d = await call("/api/diff", { robot: state.loaded, target: state.robot });
    const ops = Object.entries(d.operations).filter(([, n]) => n).map(([k, n]) => `${n} ${k}`).join(", ");
    $("diff-summary").textContent = d.same_mechanism
      ? `The same mechanism as the robot loaded${d.reason ? ` (${d.reason})` : ""}: nothing to rebuild.`
      : `From ${d.from.expression} to ${d.to.expression}: ${d.steps.length} steps, cost ${d.cost} (${ops}).`;
    for (const s of d.steps) {
      const li = document.createElement("li");
      li.textContent = `${s.operations.map((o) => o.text).join("; ")} → ${s.robot}`;
      list.appendChild(li);
    }
  } catch (e) {
    $("diff-summary").textContent = message(e);
  }
}

function setAngleUnit(unit) {
  const fields = ["roll", "pitch", "yaw"].map((k) => $(`ik-${k}`));
  const rad = fields.map((el) => (el.dataset.exact !== undefined && el.dataset.shown === el.value
    ? Number(el.dataset.exact) : angleFromShown(Number(el.value))));
  units.angle = unit;
  document.querySelectorAll('.unit[data-unit="angle"]').forEach((el) => { el.textContent = unit === "deg" ? "(°)" : "(rad)"; });
  fields.forEach((el, i) => { if (Number.isFinite(rad[i]) && el.value !== "") exact(el, angleText(rad[i]), rad[i]); });
  if (!state.model) return;
  renderSliders(state.model.joints, state.q, onSlider, setHot);
  renderDH(state.model, state.ee);
  if (state.scene) { showTool(state.scene); $("description").textContent = describe(state.model, state.scene, state.ee); }
}

// The example menu: a pointer's choice opens at once; arrow keys (or typing) only move
// the choice, which opens on Enter or when the menu loses focus; Escape goes back.
function wireExampleMenu() {
  const menu = $("example");
  let keyed = false;
  const open = () => { keyed = false; if (menu.value && menu.value !== state.example) pickExample(menu.value); };
  menu.addEventListener("keydown", (e) => {
    if (e.key === "Enter") { e.preventDefault(); open(); } else if (e.key === "Escape") { keyed = false; menu.value = state.example; } else if (e.key !== "Tab" && !e.ctrlKey && !e.metaKey) keyed = true;
  });
  menu.addEventListener("change", () => { if (!keyed) pickExample(menu.value); });
  menu.addEventListener("blur", () => { if (keyed) open(); });
}

function setOrbit(on) {
  view.setOrbit(on);
  $("orbit").setAttribute("aria-pressed", String(on));
}

// What the server offers beyond the v2 endpoints: its OpenAPI schema names them.
async function readCapabilities() {
  try {
    const res = await fetch("/openapi.json");
    if (!res.ok) return;
    const api = await res.json();
    const props = (name) => (api.components?.schemas?.[name]?.properties) || {};
    caps.geometry = Boolean(api.paths?.["/api/geometry"]);
    caps.orientation = "orientation" in props("IKRequest");
    caps.floor = "floor" in props("SceneRequest");
    caps.solutions = Boolean(api.paths?.["/api/ik/solutions"]);
  } catch (e) { /* an older server: the v2 endpoints only */ }
  document.body.dataset.api = caps.geometry ? "v3" : "v2";  // (for the tests' reports)
  $("ik-orientation-box").hidden = !caps.orientation;
  $("floor-box").hidden = !caps.floor;
}

// ---------- start ----------
function wire() {
  $("expr").addEventListener("input", () => {
    $("backdrop").textContent = "";
    later(parseTimer, onExpression, 250);
    if (commitTimer.id !== null) scheduleCommit();  // a commit waits for typing to pause
  });
  $("expr").addEventListener("blur", () => { if (commitTimer.id !== null) commit(); });
  $("expr").addEventListener("focus", () => { $("expr").dataset.touched = "true"; });
  $("share").addEventListener("click", () => share().catch((e) => status(message(e), true)));
  $("expr").addEventListener("scroll", () => { $("backdrop").scrollTop = $("expr").scrollTop; });
  $("payload").addEventListener("input", scheduleTorque);
  $("ik-current").addEventListener("click", targetFromTool);
  $("ik-solve").addEventListener("click", solveIK);
  ["x", "y", "z"].forEach((k) => $(`ik-${k}`).addEventListener("input", placeTarget));
  $("sym-show").addEventListener("click", showSymbolic);
  $("sym-cancel").addEventListener("click", () => symbolicAbort && symbolicAbort.abort());
  document.querySelectorAll("#downloads button").forEach((b) => b.addEventListener("click", () => download(b.dataset.fmt)));
  $("save-robot").addEventListener("click", () => download("robot", null));
  wireExampleMenu();
  $("open-file").addEventListener("change", () => { openFile($("open-file").files[0]); $("open-file").value = ""; });
  $("undo").addEventListener("click", undo);
  $("redo").addEventListener("click", redo);
  document.addEventListener("keydown", (e) => {
    if (!(e.ctrlKey || e.metaKey) || e.altKey) return;
    const key = e.key.toLowerCase();
    if (key !== "z" && key !== "y") return;
    if (e.target instanceof HTMLInputElement && e.target.type === "text") return;  // a field's own undo
    e.preventDefault();
    if (key === "y" || e.shiftKey) redo(); else undo();
  });
  $("view-retry").addEventListener("click", () => refreshScene());
  $("orbit").addEventListener("click", () => setOrbit(!view.orbiting));
  $("view").addEventListener("keydown", (e) => {
    const f = e.shiftKey ? 3 : 1;
    const turn = { ArrowLeft: [-5, 0], ArrowRight: [5, 0], ArrowUp: [0, 5], ArrowDown: [0, -5] }[e.key];
    if (turn) view.orbit(turn[0] * f, turn[1] * f);
    else if (e.key === "+" || e.key === "=") view.orbit(0, 0, 0.9);
    else if (e.key === "-" || e.key === "_") view.orbit(0, 0, 1 / 0.9);
    else if (e.key === "0" || e.key === "Home") view.resetView();
    else return;
    e.preventDefault();
  });
  $("reset").addEventListener("click", reset);
  $("diff-show").addEventListener("click", showDiff);
  $("fit-view").addEventListener("click", () => view.fit());
  $("reset-view").addEventListener("click", () => view.resetView());
  $("show-labels").addEventListener("change", (e) => view.setVisible({ labels: e.target.checked }));
  $("show-frames").addEventListener("change", (e) => view.setVisible({ frames: e.target.checked }));
  $("show-grid").addEventListener("change", (e) => view.setVisible({ grid: e.target.checked }));
  $("ee").addEventListener("change", () => {
    state.ee = $("ee").value;
    renderDH(state.model, state.ee);
    if (state.scene) { showTool(state.scene); $("description").textContent = describe(state.model, state.scene, state.ee); }
    targetFromTool();
    $("symbolic").innerHTML = "";
    $("sym-status").textContent = "";
    if (state.model.kind !== "closed chain") refreshTorque();
  });
  $("mode").addEventListener("change", () => refreshScene({ search: true, mode: Number($("mode").value) }));
  $("find-modes").addEventListener("click", () => refreshScene({ search: true }));
  document.querySelectorAll('input[name="angle-unit"]').forEach((r) => r.addEventListener("change", () => setAngleUnit(r.value)));
  let depth = 0;
  window.addEventListener("dragenter", (e) => { if (e.dataTransfer.types.includes("Files")) { depth++; $("drop").hidden = false; } });
  window.addEventListener("dragleave", () => { depth = Math.max(0, depth - 1); if (!depth) $("drop").hidden = true; });
  window.addEventListener("dragover", (e) => e.preventDefault());
  window.addEventListener("drop", (e) => {
    e.preventDefault();
    depth = 0;
    $("drop").hidden = true;
    openFile(e.dataTransfer.files[0]);
  });
}

async function start() {
  view = new View($("view"), {
    onHover: (name) => setHot(name),
    onRendered: rendered,
    onTargetMoved: (p) => {
      exact($("ik-x"), lengthText(p.x), p.x); exact($("ik-y"), lengthText(p.y), p.y); exact($("ik-z"), lengthText(p.z), p.z);
    },
  });
  twoFingerOrbit($("view"), view);
  palette = new Palette(state, onPaletteAdd);
  wire();
  setOrbit(!window.matchMedia("(max-width: 767px)").matches);
  // On the phone the sticky view covers the top of the page: what gets the focus scrolls
  // to below it, not under it.
  new ResizeObserver(() => {
    const panel = $("view-panel");
    const covers = panel.getBoundingClientRect().width > 0.9 * window.innerWidth;
    document.documentElement.style.scrollPaddingTop = covers ? `${panel.offsetHeight + 8}px` : "";
  }).observe($("view-panel"));
  $("check-floor").addEventListener("change", () => refreshScene());
  await readCapabilities();
  setAngleUnit("deg");
  const init = await call("/api/initial");
  $("expr").maxLength = init.limits.expression_chars;
  if (init.examples) {
    const list = await call("/api/examples");
    $("example").innerHTML = '<option value="">(choose an example)</option>' +
      list.examples.map((e) => `<option value="${escapeHtml(e.name)}" title="${escapeHtml(e.title)}">${escapeHtml(e.name)}</option>`).join("");
  }
  // a share link opens its robot; a damaged one (or a robot the server refuses) says so
  // and the page shows its first robot
  let shared = null, damaged = "";
  try {
    shared = await decodeShare(location.hash);
  } catch (e) {
    damaged = e.message;
  }
  if (shared) await loadRobot(shared.robot, shared.q, "opened the share link");
  if (!shared || !state.robot) {
    const refused = shared ? $("status").textContent : "";
    await loadRobot(init.robot, init.q);
    if (refused) status(`the share link's robot: ${refused}; shown instead: ${$("status").textContent}`, true);
    if (damaged) status(`${damaged} (${$("status").textContent})`, true);
    if ([...$("example").options].some((o) => o.value === init.robot.name)) {
      $("example").value = init.robot.name;
      state.example = init.robot.name;
    }
  }
  document.body.dataset.ready = "true";
}
start().catch((e) => status(message(e), true));
window.addEventListener("unhandledrejection", (e) => { status(message(e.reason), true); e.preventDefault(); });
