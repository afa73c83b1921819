// Inverse kinematics: the target fields (and the draggable target), Solve (one request
// at a time) and the solution picker after it.
import { call } from "./api.js";
import { angleFromShown, angleText, angleValue, lengthText, units } from "./format.js";
import { hideSolutions, markShown, showSolutions } from "./ik-picker.js";
import { parseNumber, setSliders } from "./panels.js";
import { refreshScene } from "./scene.js";
import { caps, message, page, state } from "./state.js";
import { refreshTorque } from "./torque.js";

const $ = (id) => document.getElementById(id);

// ---------- IK ----------
const IK = ["x", "y", "z", "roll", "pitch", "yaw"];
export function targetFromTool() {
  if (!state.tool) return;
  const t = state.tool;
  // The fields show the pose to display precision and keep the exact value (used while
  // the field is not edited), so that the current pose is a target the robot reaches.
  ["x", "y", "z"].forEach((k, i) => { exact($(`ik-${k}`), lengthText(t.xyz[i]), t.xyz[i]); });
  ["roll", "pitch", "yaw"].forEach((k, i) => { exact($(`ik-${k}`), angleText(t.rpy[i]), t.rpy[i]); });
  IK.forEach((k) => $(`ik-${k}`).removeAttribute("aria-invalid"));
  placeTarget();
}
export function exact(el, text, value) {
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
export function placeTarget() {
  const xyz = ["x", "y", "z"].map((k) => parseNumber($(`ik-${k}`).value));
  if (xyz.every(Number.isFinite)) page.view.placeTarget(xyz);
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
export async function solveIK() {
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
