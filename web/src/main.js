// The acdm web configurator: one page over the JSON endpoints of `acdm serve`.
// Every number shown comes from the server (the library); the modules keep the state
// (state.js), edit the robot (editing.js), show its model (model.js) and scene
// (scene.js), solve IK (ik.js), load and save robots (files.js). This one wires the
// page's controls and starts it.
import "katex/dist/katex.min.css";
import "./style.css";
import { call, later } from "./api.js";
import {
  commit, commitTimer, onExpression, onPaletteAdd, parseTimer, redo, reset, scheduleCommit, undo,
} from "./editing.js";
import { download, loadRobot, openFile, pickExample, share, showDiff } from "./files.js";
import { angleFromShown, angleText, escapeHtml, lengthText, units } from "./format.js";
import { exact, placeTarget, solveIK, targetFromTool } from "./ik.js";
import { Palette } from "./palette.js";
import { describe, renderDH, renderSliders } from "./panels.js";
import { onSlider, refreshScene, rendered, setHot, showTool } from "./scene.js";
import { decodeShare } from "./share.js";
import { caps, message, page, state, status } from "./state.js";
import { cancelSymbolic, showSymbolic } from "./symbolic.js";
import { refreshTorque, scheduleTorque } from "./torque.js";
import { twoFingerOrbit } from "./touch-orbit.js";
import { View } from "./view3d.js";

const $ = (id) => document.getElementById(id);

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
  page.view.setOrbit(on);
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
  $("sym-cancel").addEventListener("click", cancelSymbolic);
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
  $("orbit").addEventListener("click", () => setOrbit(!page.view.orbiting));
  $("view").addEventListener("keydown", (e) => {
    const f = e.shiftKey ? 3 : 1;
    const turn = { ArrowLeft: [-5, 0], ArrowRight: [5, 0], ArrowUp: [0, 5], ArrowDown: [0, -5] }[e.key];
    if (turn) page.view.orbit(turn[0] * f, turn[1] * f);
    else if (e.key === "+" || e.key === "=") page.view.orbit(0, 0, 0.9);
    else if (e.key === "-" || e.key === "_") page.view.orbit(0, 0, 1 / 0.9);
    else if (e.key === "0" || e.key === "Home") page.view.resetView();
    else return;
    e.preventDefault();
  });
  $("reset").addEventListener("click", reset);
  $("diff-show").addEventListener("click", showDiff);
  $("fit-view").addEventListener("click", () => page.view.fit());
  $("reset-view").addEventListener("click", () => page.view.resetView());
  $("show-labels").addEventListener("change", (e) => page.view.setVisible({ labels: e.target.checked }));
  $("show-frames").addEventListener("change", (e) => page.view.setVisible({ frames: e.target.checked }));
  $("show-grid").addEventListener("change", (e) => page.view.setVisible({ grid: e.target.checked }));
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
  page.view = new View($("view"), {
    onHover: (name) => setHot(name),
    onRendered: rendered,
    onTargetMoved: (p) => {
      exact($("ik-x"), lengthText(p.x), p.x); exact($("ik-y"), lengthText(p.y), p.y); exact($("ik-z"), lengthText(p.z), p.z);
    },
  });
  twoFingerOrbit($("view"), page.view);
  page.palette = new Palette(state, onPaletteAdd);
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
