// The share link: the robot shown (its robot-file mapping) and its joint values in the
// page's URL fragment, `#robot=<base64url of the deflate-raw compressed UTF-8 JSON>`
// (CompressionStream; no server state: the fragment is never sent to the server). The
// page opens such a link with that robot, read like any robot the page sends: the
// server builds and checks it; once shared, the fragment follows the robot's changes.

const PREFIX = "robot=";

function base64url(bytes) {
  let s = "";
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, "-").replace(/\//g, "_").replace(/=+$/, "");
}

function unbase64url(text) {
  const b64 = text.replace(/-/g, "+").replace(/_/g, "/");
  const bin = atob(b64 + "===".slice((b64.length + 3) % 4));
  return Uint8Array.from(bin, (c) => c.charCodeAt(0));
}

async function through(stream, bytes) {
  const out = new Blob([bytes]).stream().pipeThrough(stream);
  return new Uint8Array(await new Response(out).arrayBuffer());
}

// The fragment (without '#') that holds `{ robot, q }`.
export async function encodeShare(robot, q) {
  const json = new TextEncoder().encode(JSON.stringify({ robot, q }));
  return PREFIX + base64url(await through(new CompressionStream("deflate-raw"), json));
}

// `{ robot, q }` of a fragment, null when it holds no robot; an Error when it is damaged.
export async function decodeShare(hash) {
  const h = hash.replace(/^#/, "");
  if (!h.startsWith(PREFIX)) return null;
  let data;
  try {
    const bytes = await through(new DecompressionStream("deflate-raw"), unbase64url(h.slice(PREFIX.length)));
    data = JSON.parse(new TextDecoder("utf-8", { fatal: true }).decode(bytes));
  } catch (e) {
    throw new Error("the share link is damaged (it does not decode to a robot); the page shows its first robot instead");
  }
  if (!data || typeof data !== "object" || !data.robot || typeof data.robot !== "object" || Array.isArray(data.robot)) {
    throw new Error("the share link holds no robot; the page shows its first robot instead");
  }
  const q = Array.isArray(data.q) && data.q.every((v) => typeof v === "number" && Number.isFinite(v)) ? data.q : null;
  return { robot: data.robot, q };
}

// Once shared, the address follows the robot: each change of the robot shown (an edit,
// an undo, a robot loaded) writes its link over the fragment, so that a reload shows the
// robot as it is now. An address without a share link is left alone.
let following = Promise.resolve();
export function followShare(robot, q) {
  if (!robot || !location.hash.startsWith(`#${PREFIX}`)) return following;
  following = following.then(async () => {
    history.replaceState(null, "", `#${await encodeShare(robot, q)}`);
  }).catch(() => {});
  return following;
}
