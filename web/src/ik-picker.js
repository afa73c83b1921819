// The IK solution picker: after Solve, every branch of the target (POST
// /api/ik/solutions: one row per branch at its whole turn nearest the pose before the
// solve, named by the server: shoulder front/back, elbow up/down, wrist flip), as a list
// of toggle buttons; choosing one moves the robot there. The button of the pose shown is
// pressed (aria-pressed).
import { angleValue, escapeHtml, units } from "./format.js";

const $ = (id) => document.getElementById(id);

export function hideSolutions() {
  $("ik-solutions").hidden = true;
  $("ik-solutions-list").innerHTML = "";
  $("ik-solutions-note").textContent = "";
}

// A list of `data.solutions`; `onPick(q)` moves the robot (the caller redraws).
export function showSolutions(data, onPick) {
  const list = $("ik-solutions-list");
  list.innerHTML = "";
  const sols = data.solutions;
  const exact = sols.filter((s) => s.exact).length;
  const turns = data.rows > data.branches ? ` (${data.rows} with the whole turns the joint ranges allow; each listed at the turn nearest the pose before the solve)` : "";
  $("ik-solutions-note").textContent = data.continuum ? `${data.note}.` : sols.length
    ? `${data.branches} solution${data.branches === 1 ? "" : "s"}${turns}, ${exact} exact, nearest first; ${data.family}, ${data.method}` +
      `${data.note ? `: ${data.note}` : ""}.`
    : "no solution of this target.";
  sols.forEach((s, k) => {
    const li = document.createElement("li");
    const b = document.createElement("button");
    b.type = "button";
    b.className = "solution";
    b.dataset.index = String(k);
    b.dataset.q = JSON.stringify(s.q);
    b.setAttribute("aria-pressed", "false");
    // a numeric solve met its tolerance (not flagged exact); a closed form's or a
    // search's non-exact row is a least-squares approximation (an unreachable target)
    const off = `${s.err_pos.toExponential(1)} ${units.length} off`;
    const how = s.exact ? "exact" : data.method === "numeric" ? `numeric solve, ${off}` : `least squares, ${off}`;
    const away = units.angle === "deg" ? `${angleValue(s.distance).toFixed(0)}°` : `${s.distance.toFixed(2)} rad`;
    b.innerHTML = `<span class="solution-name">${k + 1}. ${escapeHtml(s.name)}</span> ` +
      `<span class="solution-how">${escapeHtml(how)}${s.singular ? ", singular" : ""}; ${away} from the start</span>`;
    b.addEventListener("click", () => { markShown(s.q); onPick(s.q.slice()); });
    li.appendChild(b);
    list.appendChild(li);
  });
  $("ik-solutions").hidden = false;
}

// Press the button of the solution at joint values `q` (none if no row is within 1e-6).
export function markShown(q) {
  for (const b of document.querySelectorAll("#ik-solutions-list button")) {
    const s = JSON.parse(b.dataset.q);
    const same = s.length === q.length && s.every((v, i) => Math.abs(v - q[i]) <= 1e-6);
    b.setAttribute("aria-pressed", String(same));
  }
}
