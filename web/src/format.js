// Numbers as the page shows them: lengths to 0.1 mm (0.0001 m), angles to 0.01° or
// 0.0001 rad, in the unit the user chose; the full value in the element's title.
export const units = { length: "mm", angle: "deg" };

const LENGTH_DIGITS = { mm: 1, cm: 2, m: 4, in: 3 };

function clean(v) {
  return Math.abs(v) < 1e-12 ? 0 : v;
}

// "-0.00" is shown as "0.00": a value that rounds to zero has no sign.
function fixed(v, digits) {
  const t = clean(v).toFixed(digits);
  return /^-0(\.0*)?$/.test(t) ? t.slice(1) : t;
}

export function lengthText(v) {
  return fixed(v, LENGTH_DIGITS[units.length] ?? 4);
}

export function angleValue(rad) {
  return units.angle === "deg" ? rad * 180 / Math.PI : rad;
}

export function angleFromShown(v) {
  return units.angle === "deg" ? v * Math.PI / 180 : v;
}

export function angleText(rad) {
  return fixed(angleValue(rad), units.angle === "deg" ? 2 : 4);
}

export function angleUnit() {
  return units.angle === "deg" ? "°" : "rad";
}

// A joint value: kind "R" is an angle (rad inside), "D" a length.
export function jointText(kind, v) {
  return kind === "D" ? lengthText(v) : angleText(v);
}

export function jointUnit(kind) {
  return kind === "D" ? units.length : angleUnit();
}

export function jointShown(kind, v) {
  return kind === "D" ? v : angleValue(v);
}

export function jointFromShown(kind, v) {
  return kind === "D" ? v : angleFromShown(v);
}

// <span title="full value">shown</span>
export function num(text, full) {
  const span = document.createElement("span");
  span.textContent = text;
  span.title = String(full);
  span.className = "num";
  return span;
}

export function escapeHtml(s) {
  return String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;")
    .replace(/"/g, "&quot;");
}

// A term name as HTML with its position number raised and surface code lowered:
// R1 on surface 2 → R<sup>1</sup><sub>2</sub>.
export function termHtml(name, surface) {
  const m = /^([A-Za-z]+)(\d*)(.*)$/.exec(name) || [name, name, "", ""];
  const sup = m[2] ? `<sup>${escapeHtml(m[2])}</sup>` : "";
  const sub = surface != null && surface !== "" ? `<sub>${escapeHtml(surface)}</sub>` : "";
  return `${escapeHtml(m[1])}${sup}${sub}${escapeHtml(m[3])}`;
}

const SUP = "⁰¹²³⁴⁵⁶⁷⁸⁹", SUB = "₀₁₂₃₄₅₆₇₈₉";
const digits = (s, table) => [...s].map((c) => table.indexOf(c)).join("");

// The canonical (Unicode) form of an expression as HTML: every term a <span data-term>
// with <sup>/<sub>, for hovering; operators and brackets as they are.
export function canonicalHtml(text) {
  const re = new RegExp(`([A-Z])([${SUP}]+)?([${SUB}]+)?`, "g");
  let html = "", last = 0, m;
  while ((m = re.exec(text)) !== null) {
    html += escapeHtml(text.slice(last, m.index));
    const number = m[2] ? digits(m[2], SUP) : "";
    const surface = m[3] ? digits(m[3], SUB) : null;
    const name = m[1] + number;
    html += `<span class="term" data-term="${escapeHtml(name)}">${termHtml(name, surface)}</span>`;
    last = re.lastIndex;
  }
  return html + escapeHtml(text.slice(last));
}

// "$R^{1}_{2}$" (the scene's label text) → name "R1" and surface "2".
export function parseLabel(text) {
  const m = /^\$?([A-Za-z]+)(?:\^\{([^}]*)\})?(?:_\{([^}]*)\})?\$?$/.exec(text);
  if (!m) return { name: text, surface: null };
  return { name: m[1] + (m[2] || ""), surface: m[3] ?? null };
}
