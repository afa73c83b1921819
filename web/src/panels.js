// The page's tables and lists, drawn from the server's answers (no computation here).
import {
  angleText, angleUnit, escapeHtml, jointFromShown, jointShown, jointText, jointUnit, lengthText, termHtml, units,
} from "./format.js";
import { CLASH_RGB } from "./colours.js";

const $ = (id) => document.getElementById(id);

function cell(tr, text, full) {
  const td = document.createElement("td");
  td.textContent = text;
  if (full !== undefined) td.title = String(full);
  tr.appendChild(td);
  return td;
}

export function renderCatalog(types) {
  const body = $("catalog").querySelector("tbody");
  body.innerHTML = "";
  for (const t of types) {
    const rated = t.rated_torque_Nm != null ? `${t.rated_torque_Nm} N·m`
      : t.rated_force_N != null ? `${t.rated_force_N} N` : "unknown";
    const tr = document.createElement("tr");
    cell(tr, t.name);
    cell(tr, t.kind);
    cell(tr, t.envelope ? `${t.envelope.join(" × ")} ${t.length_unit}` : "–");
    cell(tr, t.mass_kg ?? "–");
    cell(tr, rated);
    cell(tr, t.builtin ? "built-in" : "user");
    body.appendChild(tr);
  }
}

// One row per term: its name (sup/sub) and a menu of the module types of its kind.
export function renderBindings(terms, modules, types, onChange, onHover) {
  const body = $("bindings").querySelector("tbody");
  body.innerHTML = "";
  for (const t of terms) {
    const b = modules[t.name] || {};
    const tr = document.createElement("tr");
    tr.dataset.instance = t.name;
    const name = document.createElement("td");
    name.innerHTML = termHtml(t.name, null);
    tr.appendChild(name);
    const td = document.createElement("td");
    const select = document.createElement("select");
    select.id = `bind-${t.name}`;
    select.dataset.instance = t.name;
    select.setAttribute("aria-label", `module type of ${t.name}`);
    const choices = types.filter((mt) => t.kind === "N" || mt.kind === t.kind);
    if (!b.type) {
      const o = document.createElement("option");
      o.value = "";
      o.textContent = b.dh ? "(D-H only)" : "(none)";
      select.appendChild(o);
    }
    for (const mt of choices) {
      const o = document.createElement("option");
      o.value = mt.name;
      o.textContent = `${mt.name} (${mt.kind})`;
      select.appendChild(o);
    }
    select.value = b.type || "";
    select.addEventListener("change", () => onChange(t.name, select.value));
    td.appendChild(select);
    tr.appendChild(td);
    cell(tr, b.dh ? "explicit D-H" : "");
    tr.addEventListener("pointerenter", () => onHover(t.name));
    tr.addEventListener("pointerleave", () => onHover(null));
    body.appendChild(tr);
  }
}

function poseRow(table, label, pose) {
  const tr = document.createElement("tr");
  tr.className = "pose-row";
  cell(tr, label);
  const td = document.createElement("td");
  td.colSpan = 6;
  td.style.textAlign = "left";
  const xyz = pose.xyz.map(lengthText).join(", ");
  const rpy = pose.rpy.map(angleText).join(", ");
  td.innerHTML = `x y z: ${xyz} ${escapeHtml(units.length)}<br>roll pitch yaw: ${rpy} ${angleUnit()}`;
  td.title = `x y z ${pose.xyz.join(", ")}; roll pitch yaw (rad) ${pose.rpy.join(", ")}`;
  tr.appendChild(td);
  table.appendChild(tr);
}

// The modified D-H table of each end effector with base and tool rows, units in every
// column (the paper's order α, a, d, θ), full precision on hover.
export function renderDH(model, only) {
  const box = $("dh");
  box.innerHTML = "";
  const entries = Object.entries(model.dh).filter(([ee]) => !only || ee === only || Object.keys(model.dh).length === 1);
  if (!entries.length) {
    box.innerHTML = `<p class="hint">A closed chain has no single D-H table: its legs (${model.legs.map(escapeHtml).join(", ")}) meet on the platform ${escapeHtml(model.platform)}. The passive joints follow from the loops.</p>`;
    return;
  }
  for (const [ee, table] of entries) {
    const t = document.createElement("table");
    t.className = "dh";
    t.dataset.endEffector = ee;
    const L = table.length_unit, A = angleUnit();
    t.innerHTML = `<caption>to ${escapeHtml(ee)}</caption><thead><tr><th scope="col">i</th><th scope="col">joint</th>` +
      `<th scope="col">α<sub>i−1</sub> (${A})</th><th scope="col">a<sub>i−1</sub> (${L})</th>` +
      `<th scope="col">d<sub>i</sub> (${L})</th><th scope="col">θ<sub>i</sub> (${A})</th><th scope="col">kind</th></tr></thead>`;
    const body = document.createElement("tbody");
    poseRow(body, "base", table.base_pose);
    for (const r of table.rows) {
      const tr = document.createElement("tr");
      tr.dataset.instance = r.name ?? "";
      cell(tr, String(r.i));
      cell(tr, r.name ?? "");
      cell(tr, angleText(r.alpha), r.alpha);
      cell(tr, lengthText(r.a), r.a);
      cell(tr, lengthText(r.d), r.d);
      cell(tr, angleText(r.theta), r.theta);
      const kind = cell(tr, r.joint === "D" ? "D" : "R");
      kind.title = r.joint === "D" ? "displacement joint: d is its variable" : "rotary joint: θ is its variable";
      body.appendChild(tr);
    }
    poseRow(body, "tool", table.tool_pose);
    t.appendChild(body);
    box.appendChild(t);
  }
}

export function renderTorque(r) {
  let html = `<table id="torque-table"><caption class="visually-hidden">Gravity load of each joint</caption>` +
    `<thead><tr><th scope="col">joint</th><th scope="col">load</th><th scope="col">rated</th><th scope="col">peak</th><th scope="col">status</th></tr></thead><tbody>`;
  for (const j of r.joints) {
    const bad = j.status === "over rated" || j.status === "over peak";
    const u = j.unit || "N·m";
    const rated = j.rated != null ? `${j.rated} ${u}` : "unknown";
    const peak = j.peak != null ? `${j.peak} ${u}` : "unknown";
    html += `<tr class="${bad ? "fail" : ""}" data-status="${escapeHtml(j.status)}" data-instance="${escapeHtml(j.name)}"><td>${escapeHtml(j.name)}</td>` +
      `<td title="${j.torque}">${Math.abs(j.torque) < 5e-3 ? "0.00" : j.torque.toFixed(2)} ${u}</td><td>${rated}</td><td>${peak}</td>` +
      `<td>${bad ? "✗ " : ""}${escapeHtml(j.status)}</td></tr>`;
  }
  html += `</tbody></table><p>${r.verdict ? escapeHtml(r.verdict) : !r.ok ? `over rated: ${r.failing.map(escapeHtml).join(", ")}`
    : r.joints.every((j) => j.rated == null && j.peak == null) ? "no joint has a known rating: the loads are not checked"
      : r.joints.some((j) => j.rated == null) ? "the joints with a known rating are within it" : "all joints within their rated load"}</p>`;
  $("torque").innerHTML = html;
}

// A slider per joint with a field for a typed value (label, range, value, unit). Arrow
// keys step by 1° or 1 mm (Shift: 10), Page keys by 10; the field takes a decimal comma.
const MM = { mm: 1, cm: 0.1, m: 0.001, in: 1 / 25.4 };
export function jointStep(j) { return j.kind === "D" ? MM[units.length] ?? 1 : Math.PI / 180; }

export function parseNumber(text) {
  const t = String(text).trim().replace(/\u2212/g, "-");
  if (!/^[-+]?(\d+([.,]\d*)?|[.,]\d+)([eE][-+]?\d+)?$/.test(t)) return NaN;
  return Number(t.replace(",", "."));
}

export function renderSliders(joints, q, onInput, onHover) {
  const box = $("sliders");
  box.innerHTML = "";
  joints.forEach((j, i) => {
    const row = document.createElement("div");
    row.className = "slider";
    row.dataset.instance = j.name.split(".")[0];
    const id = `joint-${i}`;
    const unit = jointUnit(j.kind);
    row.innerHTML = `<label for="${id}">${escapeHtml(j.name)}</label>` +
      `<input id="${id}" type="range" data-joint="${i}" step="any" aria-describedby="${id}-range">` +
      `<input id="${id}-value" class="joint-value" type="text" inputmode="decimal" autocomplete="off" spellcheck="false" ` +
      `data-joint-value="${i}" aria-label="${escapeHtml(j.name)} value (${escapeHtml(unit)})" aria-describedby="${id}-range ${id}-error">` +
      `<span class="joint-unit" aria-hidden="true">${escapeHtml(unit)}</span>` +
      `<span class="range" id="${id}-range">${jointText(j.kind, j.lower)} to ${jointText(j.kind, j.upper)} ${unit}${j.known ? "" : " (range not given by the module)"}</span>` +
      `<p class="error joint-error" id="${id}-error" aria-live="polite"></p>`;
    const input = row.querySelector("input[type=range]");
    const field = row.querySelector(".joint-value");
    const error = row.querySelector(".joint-error");
    input.min = String(j.lower);
    input.max = String(j.upper);
    input.value = String(q[i]);
    row.dataset.q = String(q[i]);
    showSlider(row, j, q[i]);
    const set = (v) => {
      const c = Math.min(Math.max(v, j.lower), j.upper);
      input.value = String(c);
      row.dataset.q = String(c);
      showSlider(row, j, c);
      onInput(i, c);
    };
    input.addEventListener("input", () => { row.dataset.q = input.value; showSlider(row, j, Number(input.value)); onInput(i, Number(input.value), true); });
    const step = (e, v) => {
      const keys = { ArrowUp: 1, ArrowRight: 1, ArrowDown: -1, ArrowLeft: -1, PageUp: 10, PageDown: -10 };
      if (e.target === field && (e.key === "ArrowLeft" || e.key === "ArrowRight")) return;  // the caret
      if (e.key in keys) {
        e.preventDefault();
        set(v + keys[e.key] * (e.shiftKey ? 10 : 1) * jointStep(j));
      } else if (e.target === input && (e.key === "Home" || e.key === "End")) {
        e.preventDefault();
        set(e.key === "Home" ? j.lower : j.upper);
      }
    };
    input.addEventListener("keydown", (e) => step(e, Number(row.dataset.q)));
    field.addEventListener("keydown", (e) => {
      if (e.key === "Enter") { e.preventDefault(); commit(); return; }
      step(e, Number(row.dataset.q));
    });
    const commit = () => {
      if (field.value === field.dataset.shown) return;
      const v = parseNumber(field.value);
      if (!Number.isFinite(v)) {
        field.setAttribute("aria-invalid", "true");
        error.textContent = `${j.name}: give a number in ${unit} (${jointText(j.kind, j.lower)} to ${jointText(j.kind, j.upper)})`;
        return;
      }
      const inside = jointFromShown(j.kind, v);
      const c = Math.min(Math.max(inside, j.lower), j.upper);
      error.textContent = c !== inside ? `${j.name}: ${field.value.trim()} ${unit} is outside its range; set to ${jointText(j.kind, c)} ${unit}` : "";
      set(c);
    };
    field.addEventListener("change", commit);
    row.addEventListener("pointerenter", () => onHover(row.dataset.instance));
    row.addEventListener("pointerleave", () => onHover(null));
    box.appendChild(row);
  });
}

export function showSlider(row, j, v) {
  const text = jointText(j.kind, v);
  const field = row.querySelector(".joint-value");
  field.removeAttribute("aria-invalid");
  if (row.querySelector(".joint-error").textContent && document.activeElement !== field) row.querySelector(".joint-error").textContent = "";
  field.value = text;
  field.dataset.shown = text;
  field.title = String(v);
  row.querySelector("input[type=range]").setAttribute("aria-valuetext", `${text} ${jointUnit(j.kind)}`);
}

export function setSliders(joints, q) {
  document.querySelectorAll("#sliders .slider").forEach((row, i) => {
    row.querySelector("input[type=range]").value = String(q[i]);
    row.dataset.q = String(q[i]);
    showSlider(row, joints[i], q[i]);
  });
}

// Colours by module type (shapes) and by kind (modules drawn as sticks); the collision
// outline's colour when something collides.
export function renderLegend(scene, model, colourOf) {
  const entries = new Map();
  const kindName = { R: "rotary joint", D: "displacement joint", L: "link", N: "module" };
  const byName = Object.fromEntries((model.instances || []).map((i) => [i.name, i]));
  for (const sh of scene.shapes || []) if (!entries.has(sh.type)) entries.set(sh.type, colourOf(sh));
  for (const st of [...scene.sticks, ...scene.cylinders]) {
    const inst = byName[st.instance];
    if (!inst || (scene.shapes || []).some((sh) => sh.instance === st.instance)) continue;
    const label = inst.type ? inst.type : `${kindName[inst.kind] || inst.kind} (D-H)`;
    if (!entries.has(label)) entries.set(label, colourOf(st));
  }
  if ((scene.polygons || []).length && !(scene.shapes || []).length && model.kind === "closed chain") {
    entries.set("base and platform", scene.polygons[0].colour);
  }
  if ((scene.collisions?.colliding || []).length) entries.set("in collision (outline)", CLASH_RGB);
  const ul = $("legend");
  ul.innerHTML = "";
  for (const [label, c] of entries) {
    const li = document.createElement("li");
    const rgb = c.map((v) => Math.round(v * 255)).join(", ");
    li.innerHTML = `<span class="swatch" style="background: rgb(${rgb})"></span>${escapeHtml(label)}`;
    ul.appendChild(li);
  }
}

export function poseText(name, tool) {
  const xyz = tool.xyz.map(lengthText).join(", ");
  const rpy = tool.rpy.map(angleText).join(", ");
  return `${name}: x y z (${xyz}) ${units.length}; roll pitch yaw (${rpy}) ${angleUnit()}`;
}

// A sentence or two that say what the canvas shows (its text alternative).
export function describe(model, scene, ee) {
  const counts = {};
  for (const i of model.instances) counts[i.kind] = (counts[i.kind] || 0) + 1;
  const words = { R: "rotary joint", D: "displacement joint", L: "link", N: "module" };
  const parts = Object.entries(counts).map(([k, n]) => `${n} ${words[k] || k}${n > 1 ? "s" : ""}`);
  const tool = scene.tool && scene.tool[ee];
  let text = `${model.name}: a ${model.kind} of ${model.instances.length} modules (${parts.join(", ")}), ` +
    `${model.dof} ${model.kind === "closed chain" ? "actuated joints" : "joints"}.`;
  if (model.kind === "closed chain") {
    text += ` ${model.legs.length} legs join the base to the platform ${model.platform}; mobility ${model.mobility.mobility}.`;
  }
  if (tool) text += ` The tool ${poseText(ee, tool)}.`;
  const clash = collisionText(scene.collisions);
  if (clash) text += ` In collision: ${clash}.`;
  return text;
}

export function shownJoint(kind, v) { return jointShown(kind, v); }

// What collides, in the user's words where the server gives them (pairs[].text), else by
// the shapes' names; "" when nothing does.
export function collisionText(c) {
  if (!c) return "";
  if (Array.isArray(c.pairs) && c.pairs.length) return c.pairs.map((p) => p.text || `${p.a_label} with ${p.b_label}`).join("; ");
  return (c.colliding || []).map((p) => p.join(" with ")).join("; ");
}
