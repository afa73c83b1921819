// The 3D scene: one request at a time, the latest joint values win; busy, failed and
// retry states next to the view; the tool pose; the joint sliders' input; hover.
import { busy, call } from "./api.js";
import { colourFunction } from "./colours.js";
import { escapeHtml, lengthText, units } from "./format.js";
import { markShown } from "./ik-picker.js";
import { collisionText, describe, poseText, renderLegend, setSliders } from "./panels.js";
import { caps, message, page, state, status } from "./state.js";
import { scheduleTorque } from "./torque.js";

const $ = (id) => document.getElementById(id);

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

export async function refreshScene(options = {}) {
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
    const how = page.view.draw(s, state.meshes, state.colourOf);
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

export function rendered() {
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

export function showTool(s) {
  const tool = s.tool[state.ee] || Object.values(s.tool)[0];
  const el = $("tool");
  el.dataset.xyz = JSON.stringify(tool.xyz);
  el.dataset.q = JSON.stringify(s.q);
  el.dataset.endEffector = state.ee;
  el.textContent = poseText(state.ee, tool);
  el.title = `x y z ${tool.xyz.join(", ")}; roll pitch yaw (rad) ${tool.rpy.join(", ")}`;
  state.tool = tool;
}

// Joint input: the values taken and the scene asked for at once (not at the next frame:
// that was up to a frame more per move); while a request is in flight, refreshScene
// keeps only the latest values, sent when it is answered.
export function onSlider(i, v) {
  state.q[i] = v;
  markShown(state.q);
  perf.inputs.push({ seq: ++perf.seq, t: performance.now() });
  refreshScene();
  scheduleTorque();
}

// ---------- hover: a term, its binding row, its slider, its label and its shapes ----------
export function setHot(name) {
  page.view.highlight(name);
  document.querySelectorAll("[data-instance], .term").forEach((el) => {
    const key = el.dataset.instance ?? el.dataset.term;
    if (el.tagName === "DIV" && el.classList.contains("label3d")) return;
    el.classList.toggle("hot", name !== null && key === name);
  });
}
