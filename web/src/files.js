// Robots in and out: downloads, opening a file, the examples, the build plan from the
// loaded robot, the share link.
import { busy, call } from "./api.js";
import { tryRobot, updateButtons } from "./editing.js";
import { targetFromTool } from "./ik.js";
import { renderCatalog } from "./panels.js";
import { encodeShare } from "./share.js";
import { copy, message, page, state, status } from "./state.js";

const $ = (id) => document.getElementById(id);

// ---------- downloads ----------
export async function download(fmtName, where = "downloads-error") {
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

// ---------- a robot loaded: an example, a file, the start, a share link ----------
export async function loadRobot(robot, q = null, label = "") {
  busy(1);
  try {
    const [cat, parsed] = await Promise.all([
      call(`/api/catalog${(robot.catalogs || []).map((c, i) => `${i ? "&" : "?"}catalogs=${encodeURIComponent(c)}`).join("")}`),
      call("/api/parse", { expression: robot.expression || "" })]);
    state.types = cat.types;
    renderCatalog(state.types);
    page.palette.render();
    state.bindings = copy(robot.modules || {});  // bindings start again with each robot
    state.terms = null;
    state.meshes = {};
    state.ee = null;
    $("expr").value = robot.expression || "";
    $("backdrop").textContent = "";
    page.view.fresh = true;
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

export async function openFile(file) {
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

export async function pickExample(name) {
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

export async function showDiff() {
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

// The share link: the robot and its joint values in the URL's fragment (share.js).
export async function share() {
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
