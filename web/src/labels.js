// Labels of the 3D view that do not overlap: after each render, every label, top to
// bottom, is moved off the labels placed before it to the nearest free place inside the
// view (offsets in steps of half its width and its height, nearest first); a label with no
// free place near it is hidden (class "crowded", its module still named in the legend, the
// description and the tables). Written by hand: a greedy pass over a few dozen boxes, no
// library does this for CSS2DRenderer's elements.
const OFFSETS = [];
for (let i = -6; i <= 6; i++) for (let j = -8; j <= 8; j++) OFFSETS.push([i, j]);
OFFSETS.sort((a, b) => (a[0] * a[0] * 4 + a[1] * a[1]) - (b[0] * b[0] * 4 + b[1] * b[1]));

export function separateLabels(root) {
  const items = [...root.querySelectorAll(".label3d")].filter((el) => el.parentNode.style.display !== "none");
  for (const el of items) { el.style.transform = ""; el.classList.remove("crowded"); }
  const rects = items.map((el) => el.getBoundingClientRect());
  const box = root.getBoundingClientRect();
  const order = items.map((_, i) => i).sort((a, b) => rects[a].top - rects[b].top || rects[a].left - rects[b].left);
  const placed = [];
  for (const i of order) {
    const r = rects[i];
    if (!r.width) continue;
    const w = r.width / 2 + 1, h = r.height + 1;
    const inside = r.left >= box.left && r.right <= box.right && r.top >= box.top && r.bottom <= box.bottom;
    let found = null;
    for (const [a, b] of OFFSETS) {
      const dx = a * w, dy = b * h;
      const left = r.left + dx, right = r.right + dx, top = r.top + dy, bottom = r.bottom + dy;
      if ((dx || dy || inside) && (left < box.left || right > box.right || top < box.top || bottom > box.bottom)) continue;
      if (!placed.some((p) => left < p.right && p.left < right && top < p.bottom && p.top < bottom)) {
        found = { left, right, top, bottom, dx, dy };
        break;
      }
    }
    if (!found) { items[i].classList.add("crowded"); continue; }
    placed.push(found);
    if (found.dx || found.dy) items[i].style.transform = `translate(${found.dx}px, ${found.dy}px)`;
  }
}
