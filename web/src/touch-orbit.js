// Two fingers orbit the camera, one finger scrolls the page: the phone's view when
// "Orbit by drag" is off (its default there). The view lets the browser pan the page
// (touch-action: pan-x pan-y), so a one-finger swipe scrolls as anywhere else; a gesture
// with two fingers on the view is the page's: its moves are cancelled for the browser
// (no scroll, no page zoom) and turn the camera — the fingers' mean motion orbits it
// (0.4° a pixel), their spread zooms. With "Orbit by drag" on, OrbitControls takes every
// touch (one finger orbits) and this stays out of the way.
const DEG_PER_PX = 0.4;

export function twoFingerOrbit(box, view) {
  let last = null;  // { x, y, spread } of the two fingers at the previous move
  const two = (e) => {
    const [a, b] = [e.touches[0], e.touches[1]];
    return { x: (a.clientX + b.clientX) / 2, y: (a.clientY + b.clientY) / 2,
      spread: Math.hypot(a.clientX - b.clientX, a.clientY - b.clientY) };
  };
  box.addEventListener("touchstart", (e) => {
    if (view.orbiting || e.touches.length !== 2) { last = null; return; }
    last = two(e);
    e.preventDefault();
  }, { passive: false });
  box.addEventListener("touchmove", (e) => {
    if (view.orbiting || e.touches.length !== 2) return;
    if (e.cancelable) e.preventDefault();
    const now = two(e);
    if (last) {
      const zoom = last.spread > 0 && now.spread > 0 ? last.spread / now.spread : 1;
      view.orbit(-(now.x - last.x) * DEG_PER_PX, (now.y - last.y) * DEG_PER_PX, zoom);
      box.dataset.touchOrbits = String(Number(box.dataset.touchOrbits || 0) + 1);
    }
    last = now;
  }, { passive: false });
  const end = (e) => { if (e.touches.length !== 2) last = null; };
  box.addEventListener("touchend", end);
  box.addEventListener("touchcancel", end);
}
