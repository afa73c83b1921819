// The joint-level check: gravity torques against the ratings at the pose shown.
import { call, later } from "./api.js";
import { renderTorque } from "./panels.js";
import { message, state } from "./state.js";

const $ = (id) => document.getElementById(id);

// ---------- joint-level check ----------
const torqueTimer = { id: null };
export function scheduleTorque() { if (state.model.kind !== "closed chain") later(torqueTimer, refreshTorque, 150); }
export async function refreshTorque() {
  const mass = Number($("payload").value);
  const payload = $("payload");
  if (!Number.isFinite(mass) || mass < 0) {
    payload.setAttribute("aria-invalid", "true");
    $("torque").textContent = "the payload must be a mass of 0 kg or more";
    return;
  }
  payload.removeAttribute("aria-invalid");
  try {
    renderTorque(await call("/api/torque", { robot: state.robot, q: state.q, payload_kg: mass, end_effector: state.ee }));
  } catch (e) {
    $("torque").textContent = message(e);
  }
}
