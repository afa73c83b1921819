// Requests to the server, and the count of what is in flight (requests and debounce
// timers): the end-to-end tests wait for body[data-pending="0"] before reading the page.
let pending = 0;
export function busy(delta) {
  pending += delta;
  document.body.dataset.pending = String(pending);
}

export function later(timer, fn, ms) {
  if (timer.id !== null) clearTimeout(timer.id);
  else busy(1);
  timer.id = setTimeout(() => { timer.id = null; busy(-1); fn(); }, ms);
}

// An answer the server refused: its message (never a stack or a status line alone).
export class Refused extends Error {
  constructor(error, status) {
    super(error && error.message ? error.message : `the server answered ${status}`);
    this.error = error || {};
    this.status = status;
  }
}

export async function call(path, body, { signal } = {}) {
  busy(1);
  try {
    const init = body === undefined ? { signal } : {
      method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body), signal,
    };
    let res;
    try {
      res = await fetch(path, init);
    } catch (e) {
      if (e.name === "AbortError") throw e;
      throw new Refused({ message: "the server cannot be reached (is acdm serve still running?)" }, 0);
    }
    if (!res.ok) {
      const data = await res.json().catch(() => ({}));
      throw new Refused(data.error, res.status);
    }
    const type = res.headers.get("content-type") || "";
    if (type.startsWith("application/json")) return await res.json();
    if (type.startsWith("text/") || type.includes("xml") || type.includes("yaml")) return { text: await res.text(), headers: res.headers };
    return { blob: await res.blob(), headers: res.headers };  // a zip
  } finally {
    busy(-1);
  }
}
