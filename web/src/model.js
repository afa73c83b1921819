// The model of the robot shown: status, canonical form, bindings, parts list, sliders,
// D-H tables, a closed chain's mobility; then its scene and joint-level check.
import { canonicalHtml, escapeHtml, units } from "./format.js";
import { hideSolutions } from "./ik-picker.js";
import { renderParts } from "./palette.js";
import { renderBindings, renderDH, renderSliders } from "./panels.js";
import { onSlider, refreshScene, setHot } from "./scene.js";
import { page, state, status } from "./state.js";
import { refreshTorque } from "./torque.js";

const $ = (id) => document.getElementById(id);

// ---------- the model: sliders, tables, closed-chain panel ----------
export async function showModel(model, q) {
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
  renderBindings(terms, state.robot.modules, state.types,
    (name, type) => page.onBinding(name, type), setHot);
  renderParts(model, state.types);
  page.palette.markFit();
  const sameJoints = previous && previous.kind === model.kind &&
    previous.joints.map((j) => j.name).join() === model.joints.map((j) => j.name).join();
  if (q && q.length === model.joints.length) state.q = q.slice();
  else if (!sameJoints) {
    state.q = closed ? model.home.q_actuated.slice() : model.joints.map((j) => Math.min(Math.max(0, j.lower), j.upper));
    page.view.fresh = true;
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
