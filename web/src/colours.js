// Colours of module types, the same for a type in every robot of a catalog: a type's
// place in the catalog (the server's list of module types, which does not depend on the
// robot) picks its colour from a palette without reds, pinks or magentas, so that red
// means a collision and nothing else (CLASH_RGB: the outline and tint of colliding shapes).
// A type outside the catalog takes a colour by its name's hash; two types of one robot that
// would share a colour take the next free one.
export const CLASH_RGB = [0.86, 0.0, 0.0];

const PALETTE = [
  [0.122, 0.466, 0.706], [1.000, 0.600, 0.100], [0.173, 0.627, 0.173], [0.580, 0.404, 0.741],
  [0.090, 0.745, 0.812], [0.737, 0.741, 0.133], [0.549, 0.412, 0.294], [0.600, 0.600, 0.600],
  [0.100, 0.250, 0.550], [0.650, 0.850, 0.400], [0.950, 0.800, 0.300], [0.200, 0.450, 0.400],
];

function hash(text) {  // FNV-1a, 32 bits
  let h = 0x811c9dc5;
  for (let i = 0; i < text.length; i++) { h ^= text.charCodeAt(i); h = Math.imul(h, 0x01000193) >>> 0; }
  return h;
}

// type name → [r, g, b] (0–1) for the types of one robot; `catalog`: every type's name in
// the catalog's order.
export function typeColours(types, catalog = []) {
  const out = new Map(), used = new Set();
  const place = new Map(catalog.map((name, k) => [name, k]));
  for (const t of [...new Set(types)].sort((a, b) => (place.get(a) ?? 1e9) - (place.get(b) ?? 1e9) || (a < b ? -1 : 1))) {
    let k = (place.has(t) ? place.get(t) : hash(t)) % PALETTE.length;
    for (let n = 0; n < PALETTE.length && used.has(k); n++) k = (k + 1) % PALETTE.length;
    used.add(k);
    out.set(t, PALETTE[k]);
  }
  return out;
}

// The colour of a scene item (shape, stick, cylinder): its module type's, else the server's
// colour by kind (greys and browns for instances without a type).
export function colourFunction(scene, model, catalog) {
  const byName = Object.fromEntries((model.instances || []).map((i) => [i.name, i]));
  const types = [...(scene.shapes || []).map((s) => s.type),
    ...(model.instances || []).filter((i) => i.type).map((i) => i.type)];
  const table = typeColours(types, catalog);
  const fn = (item) => {
    const type = item.type || byName[item.instance]?.type;
    return type && table.has(type) ? table.get(type) : item.colour;
  };
  fn.key = JSON.stringify([...table.entries()]);
  return fn;
}
