// Labels of the 3D view that do not overlap: after each render, every label is moved up
// or down (in steps of its own height, nearest free place first, never out of the view)
// off the labels placed before it, top to bottom. Written by hand: a greedy pass over a few dozen boxes, no
// library does this for CSS2DRenderer's elements.
export function separateLabels(root) {
  const items = [...root.querySelectorAll(".label3d")].filter((el) => el.parentNode.style.display !== "none");
  for (const el of items) el.style.transform = "";
  const rects = items.map((el) => el.getBoundingClientRect());
  const box = root.getBoundingClientRect();
  const order = items.map((_, i) => i).sort((a, b) => rects[a].top - rects[b].top || rects[a].left - rects[b].left);
  const placed = [];
  for (const i of order) {
    const r = rects[i];
    if (!r.width) continue;
    const h = r.height + 1;
    let dy = 0;
    for (let k = 0; k < 60; k++) {
      const off = k === 0 ? 0 : (k % 2 ? 1 : -1) * Math.ceil(k / 2) * h;
      if (off && (r.top + off < box.top || r.bottom + off > box.bottom)) continue;  // stays in the view
      if (!placed.some((p) => r.left < p.right && p.left < r.right && r.top + off < p.bottom && p.top < r.bottom + off)) {
        dy = off;
        break;
      }
    }
    placed.push({ left: r.left, right: r.right, top: r.top + dy, bottom: r.bottom + dy });
    if (dy) items[i].style.transform = `translateY(${dy}px)`;
  }
}
