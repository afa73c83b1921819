// The symbolic model: A_i at once, then T with progress and cancel.
import katex from "katex";
import { call } from "./api.js";
import { message, state } from "./state.js";

const $ = (id) => document.getElementById(id);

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
export async function showSymbolic() {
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

export function cancelSymbolic() {
  if (symbolicAbort) symbolicAbort.abort();
}
