// The page's state: the robot being edited and what the server said of it, the server's
// capabilities, the page's parts, and the status line.
import { Refused } from "./api.js";
import { History } from "./history.js";

const $ = (id) => document.getElementById(id);
export const copy = (x) => JSON.parse(JSON.stringify(x));

export const state = {
  robot: null,      // the robot shown (last valid), a robot-file mapping
  loaded: null,     // the robot as loaded (example, file, start): reset and the diff
  history: new History(),  // committed edits: undo and redo
  bindings: {},     // bindings seen since the robot was loaded, by instance name
  types: [],
  model: null,
  scene: null,
  meshes: {},
  q: [],
  qFull: null,      // a closed chain's full joint vector (its assembly)
  qStart: null,     // the pose a loaded robot is shown at first
  ee: null,
  mode: 0,
  stale: false,
  example: "",      // the example loaded last (the menu's committed value)
  geometry: null,   // the shapes of /api/geometry for state.robot (servers that offer it)
  colourOf: null,   // the colours of the robot's module types
};
// What the server offers beyond the v2 endpoints (read from its OpenAPI schema at start).
export const caps = { geometry: false, orientation: false, floor: false, solutions: false };
// The page's parts built at start: the 3D view (view3d.js) and the palette (palette.js),
// and the handler of a changed module binding (editing.js sets it; model.js calls it, so
// that the two modules do not import each other).
export const page = { view: null, palette: null, onBinding: null };

export function status(text, bad = false) {
  const s = $("status");
  s.textContent = text;
  s.className = bad ? "bad" : "";
}

export function message(e) {
  if (e instanceof Refused) return e.message;
  return `something went wrong on this page (${e && e.message ? e.message : e})`;
}
