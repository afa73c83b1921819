// The module palette and the parts list, both read from the loaded catalog
// (/api/catalog's types: kind, surfaces, connectors, mass) and the model's instances.
//
// Palette: pick a module type and the connector (surface code) its next module will join,
// then "Add": the term (R7, or R7_2 for a connector other than the type's default) is
// inserted at the editor's cursor (at the end when it never had the focus), joined by
// `·` (serial) or `×` (a multi-DOF joint). The term before the cursor gives the connector
// the new module is joined to: types whose mount connector does not fit it (CoBRA's rule:
// same type and size, genders f–m or both h) are offered but marked, and the server,
// which checks every join, says why a robot is refused. acdm's own types have no
// connectors: every one fits.
import { escapeHtml } from "./format.js";

const $ = (id) => document.getElementById(id);

// CoBRA's join rule (acdm.catalog.parts.Connector.joins), for the palette's hints only.
export function joins(a, b) {
  const sameSize = JSON.stringify(a.size || []) === JSON.stringify(b.size || []);
  const genders = (a.gender === "h" && b.gender === "h") ||
    (a.gender === "m" && b.gender === "f") || (a.gender === "f" && b.gender === "m");
  return a.type === b.type && sameSize && genders;
}

function outputConnector(type, code) {
  if (!type || !type.connectors) return null;
  const c = code == null ? type.default_surface : code;
  return type.connectors.find((k) => k.code === Number(c)) || null;
}

function mountConnector(type) {
  return type && type.connectors ? type.connectors.find((k) => k.code === null) || null : null;
}

// The term just before position `at` of `text`: its name and surface code (or null).
export function termBefore(text, at) {
  const re = /([A-Za-z]+\d+)(?:_(\d+))?/g;
  let m, last = null;
  while ((m = re.exec(text.slice(0, at))) !== null) last = { name: m[1], code: m[2] ? Number(m[2]) : null };
  return last;
}

// An instance name of `kind` not used in `text`: the letter and the next free number.
export function freeName(kind, text) {
  const used = new Set((text.match(/\d+/g) || []).map(Number));
  let n = 1;
  while (used.has(n)) n += 1;
  return `${kind}${n}`;
}

export class Palette {
  // `state` is the page's (types, robot, ...); `onAdd(text, name, type)` applies an edit.
  constructor(state, onAdd) {
    this.state = state;
    this.onAdd = onAdd;
    $("palette-type").addEventListener("change", () => this.showConnectors());
    $("palette-add").addEventListener("click", () => this.add());
    $("expr").addEventListener("keyup", () => this.markFit());
    $("expr").addEventListener("click", () => this.markFit());
  }

  render() {
    const types = this.state.types;
    const select = $("palette-type");
    const kept = select.value;
    const kinds = [["R", "rotary"], ["D", "displacement"], ["L", "links"], ["N", "several joints"]];
    select.innerHTML = kinds.map(([k, label]) => {
      const of = types.filter((t) => t.kind === k);
      return of.length ? `<optgroup label="${label}">${of.map((t) =>
        `<option value="${escapeHtml(t.name)}">${escapeHtml(t.name)} (${k})</option>`).join("")}</optgroup>` : "";
    }).join("");
    if ([...select.options].some((o) => o.value === kept)) select.value = kept;
    this.showConnectors();
  }

  type() { return this.state.types.find((t) => t.name === $("palette-type").value) || null; }

  showConnectors() {
    const t = this.type();
    const select = $("palette-connector");
    if (!t) { select.innerHTML = ""; return; }
    select.innerHTML = Object.keys(t.surfaces).map((code) => {
      const c = outputConnector(t, code);
      const what = c ? `${c.id}, ${c.gender} ${c.type || "untyped"}` : `surface ${code}`;
      const dflt = Number(code) === Number(t.default_surface) ? " (default)" : "";
      return `<option value="${code}">${code}: ${escapeHtml(what)}${dflt}</option>`;
    }).join("");
    select.value = String(t.default_surface);
    $("palette-op-cross").disabled = t.kind === "L";
    if (t.kind === "L") $("palette-op-serial").checked = true;
    this.markFit();
  }

  // Whether the chosen type's mount fits the connector of the term before the cursor.
  markFit() {
    const t = this.type();
    const note = $("palette-fit");
    const expr = $("expr");
    const before = termBefore(expr.value, this.cursor());
    const prevType = before && this.state.robot && this.state.robot.modules[before.name]
      ? this.state.types.find((x) => x.name === this.state.robot.modules[before.name].type) : null;
    const out = outputConnector(prevType, before ? before.code : null);
    const mount = mountConnector(t);
    note.dataset.fits = "";
    if (!t) { note.textContent = ""; return; }
    if (!before) { note.textContent = `${t.name} starts the expression.`; return; }
    if (!out || !mount) { note.textContent = `${t.name} is joined after ${before.name}.`; return; }
    const ok = joins(out, mount);
    note.dataset.fits = String(ok);
    note.textContent = ok ? `${t.name}'s ${mount.id} fits ${before.name}'s ${out.id}.`
      : `${t.name}'s ${mount.id} (${mount.gender} ${mount.type}) does not fit ${before.name}'s ` +
        `${out.id} (${out.gender} ${out.type}): the server will refuse that join.`;
  }

  // Where the term goes: the editor's cursor once it had the focus, else the end.
  cursor() {
    const expr = $("expr");
    return expr.dataset.touched ? expr.selectionStart : expr.value.length;
  }

  add() {
    const t = this.type();
    if (!t) return;
    const expr = $("expr");
    const text = expr.value;
    const at = this.cursor();
    const name = freeName(t.kind, text);
    const code = Number($("palette-connector").value);
    const term = code === Number(t.default_surface) ? name : `${name}_${code}`;
    const op = $("palette-op-cross").checked ? "×" : "·";
    const head = text.slice(0, at).replace(/\s+$/, ""), tail = text.slice(at).replace(/^\s+/, "");
    const joined = head ? `${head} ${op} ${term}` : term;
    const next = tail ? `${joined} ${tail}` : joined;
    expr.value = next;
    expr.setSelectionRange(joined.length, joined.length);
    expr.dataset.touched = "true";
    this.onAdd(next, name, t.name);
  }
}

// The parts list: one row per module type of the robot shown, with its count and mass
// (kg, the catalog's; "unknown" where it has none: an instance with no type), and the
// total (a lower bound when some mass is unknown).
export function renderParts(model, types) {
  const body = $("parts").querySelector("tbody");
  body.innerHTML = "";
  const rows = new Map();
  for (const i of model.instances) {
    const key = i.type || "(no module type)";
    if (!rows.has(key)) rows.set(key, { type: i.type, names: [] });
    rows.get(key).names.push(i.name);
  }
  let total = 0, unknown = 0;
  for (const [key, r] of rows) {
    const t = r.type ? types.find((x) => x.name === r.type) : null;
    const mass = t && Number.isFinite(t.mass_kg) ? t.mass_kg : null;
    if (mass === null) unknown += r.names.length; else total += mass * r.names.length;
    const tr = document.createElement("tr");
    tr.dataset.type = key;
    tr.innerHTML = `<td>${escapeHtml(key)}</td><td>${r.names.length}</td>` +
      `<td>${mass === null ? "unknown" : fmtKg(mass)}</td>` +
      `<td>${mass === null ? "unknown" : fmtKg(mass * r.names.length)}</td>` +
      `<td>${r.names.map(escapeHtml).join(", ")}</td>`;
    body.appendChild(tr);
  }
  const n = model.instances.length;
  $("parts-total").textContent = `${n} module${n === 1 ? "" : "s"}, ` +
    (unknown ? `at least ${fmtKg(total)} kg (the mass of ${unknown} unknown)` : `${fmtKg(total)} kg in all`);
  $("parts-total").dataset.kg = String(total);
  $("parts-total").dataset.unknown = String(unknown);
}

function fmtKg(v) { return String(Math.round(v * 1000) / 1000); }
