// Editing the robot: the expression editor with live parsing, the bindings, the
// not-current state (a parse or binding error keeps the last valid robot), and undo/redo
// (one step per committed edit).
import { busy, call } from "./api.js";
import { escapeHtml } from "./format.js";
import { showModel } from "./model.js";
import { renderBindings } from "./panels.js";
import { setHot } from "./scene.js";
import { followShare } from "./share.js";
import { copy, message, page, state, status } from "./state.js";

const $ = (id) => document.getElementById(id);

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
export const parseTimer = { id: null };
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

export async function onExpression() {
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
export const commitTimer = { id: null };
export function scheduleCommit() {
  if (commitTimer.id !== null) clearTimeout(commitTimer.id);
  commitTimer.id = setTimeout(commit, 1000);
}
export function commit() {
  if (commitTimer.id !== null) { clearTimeout(commitTimer.id); commitTimer.id = null; }
  if (state.robot) state.history.commit(state.robot);
  updateButtons();
}

// ---------- a robot change: checked by the server, then shown (or refused) ----------
let modelSeq = 0;
export async function tryRobot(robot, { parsed = null, q = null } = {}) {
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
export async function onPaletteAdd(text, name, type) {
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

export function onBinding(name, type) {
  const modules = { ...state.robot.modules };
  modules[name] = { ...modules[name], type };
  if (!type) delete modules[name].type;
  state.bindings[name] = modules[name];
  tryRobot({ ...state.robot, modules }).then((ok) => { if (ok) commit(); });
}
page.onBinding = onBinding;

export function updateButtons() {
  $("undo").disabled = !state.history.canUndo(state.robot);
  $("redo").disabled = !state.history.canRedo();
  $("reset").disabled = !state.loaded || JSON.stringify(state.loaded) === JSON.stringify(state.robot);
  const edited = state.loaded && JSON.stringify(state.loaded) !== JSON.stringify(state.robot);
  $("diff-summary").textContent = edited
    ? "The robot differs from the one loaded: show the build plan to see how to reassemble it."
    : "This is the robot as loaded. Edit it: the build plan from the loaded robot to the edited one is shown here.";
  $("diff-show").disabled = !edited;
  followShare(state.robot, state.q);
  if (!edited) $("diff-steps").innerHTML = "";
}

// ---------- undo, redo and reset: a committed robot shown again ----------
async function restore(robot) {
  $("expr").value = robot.expression;
  state.bindings = { ...state.bindings, ...copy(robot.modules || {}) };
  const parsed = await call("/api/parse", { expression: robot.expression });
  await tryRobot(copy(robot), { parsed: parsed.ok ? parsed : null });
}

export async function undo() {
  if (commitTimer.id !== null) { clearTimeout(commitTimer.id); commitTimer.id = null; }
  const robot = state.history.undo(state.robot);
  if (robot) await restore(robot);
  updateButtons();
}

export async function redo() {
  commit();
  const robot = state.history.redo();
  if (robot) await restore(robot);
  updateButtons();
}

export async function reset() {
  if (!state.loaded) return;
  commit();
  await restore(state.loaded);
  commit();
}
