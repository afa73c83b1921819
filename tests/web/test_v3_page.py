"""The web configurator v3 page (issue #28) in headless Chromium at 1280×800 and 390×844:
joint feedback (frame times measured and printed, not asserted as timing; no shader
compiled per update), the 3D view in sight while a slider has the focus, typed joint
values and key steps, busy/failure/retry states and no double submit, collisions outlined
in a colour no module uses, undo/redo, tab order, target sizes, keyboard camera and
example menu, closed-chain labels that do not overlap, axe in every state.

Screenshots go to ``tests/web/artifacts/v3-*.png``. Uses the browser, server and ``Page``
of :mod:`tests.web.test_e2e` (skipped with its reasons).
"""

from __future__ import annotations

import itertools
import json
import math
import statistics
from typing import Any

import numpy as np
import pytest

import acdm
from tests.web.conftest import EXAMPLES, PAPER
from tests.web.test_e2e import AXE, Page, target_fields

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


def axe_clean(page: Page, state: str) -> None:
    """No serious or critical axe violation in the page's current state."""
    if not page.evaluate("typeof axe !== 'undefined'"):
        page.add_script_tag(content=AXE.read_text("utf-8"))
    result = page.evaluate("async () => await axe.run(document, {resultTypes: ['violations']})")
    bad = [(v["id"], v["impact"], [n["target"] for n in v["nodes"]][:3])
           for v in result["violations"] if v["impact"] in ("serious", "critical")]
    assert not bad, (state, bad)


def inside_viewport(page: Page, selector: str) -> None:
    box = page.locator(selector).bounding_box()
    h = page.evaluate("window.innerHeight")
    w = page.evaluate("window.innerWidth")
    assert box is not None, selector
    assert box["y"] >= -0.5 and box["y"] + box["height"] <= h + 0.5, (selector, box, h)
    assert box["x"] >= -0.5 and box["x"] + box["width"] <= w + 0.5, (selector, box, w)


def q_shown(page: Page) -> np.ndarray:
    return np.array(json.loads(page.locator("#tool").get_attribute("data-q")))


def measures(page: Page, name: str) -> list[float]:
    got: list[float] = page.evaluate(
        f"performance.getEntriesByName('{name}').map((e) => e.duration)")
    return got


def summary(values: list[float]) -> str:
    if not values:
        return "none"
    v = sorted(values)
    p90 = v[min(len(v) - 1, math.ceil(0.9 * len(v)) - 1)]
    return f"n={len(v)} median {statistics.median(v):.1f} ms, p90 {p90:.1f} ms, max {v[-1]:.1f} ms"


DRAG = """async ([selector, n]) => {
  const el = document.querySelector(selector);
  const lo = Number(el.min), hi = Number(el.max);
  const t0 = performance.now();
  for (let k = 0; k < n; k++) {
    el.value = String(lo / 4 + (hi / 4 - lo / 4) * (0.5 + 0.5 * Math.sin(k / 12)));
    el.dispatchEvent(new Event("input"));
    await new Promise((r) => requestAnimationFrame(r));
  }
  return performance.now() - t0;
}"""


# -- points 4 and 5: joint feedback, the view in sight, typed values, key steps ------------

@pytest.mark.parametrize("example", ["paper-6dof", "improv-6dof"])
def test_joint_feedback_view_in_sight_and_steps(page: Page, example: str) -> None:
    if example != "paper-6dof":
        page.example(example)
    robot = acdm.load(EXAMPLES / f"{example}.yaml")
    n = robot.dof
    last = f"#sliders input[data-joint='{n - 1}']"
    page.locator(last).focus()
    page.wait_for_timeout(100)
    inside_viewport(page, "#view")  # the robot stays in sight while its last joint has the focus
    inside_viewport(page, last)
    view, slider = page.locator("#view-panel").bounding_box(), page.locator(last).bounding_box()
    assert slider["y"] >= view["y"] + view["height"] or slider["x"] >= view["x"] + view["width"], \
        "the focused slider is under the 3D view"
    # steps of 1° a key, 10 with Shift; a typed value with a decimal comma
    q0 = q_shown(page)
    page.keyboard.press("ArrowUp")
    page.idle()
    assert q_shown(page)[n - 1] - q0[n - 1] == pytest.approx(math.radians(1), abs=1e-12)
    page.keyboard.press("Shift+ArrowUp")
    page.idle()
    assert q_shown(page)[n - 1] - q0[n - 1] == pytest.approx(math.radians(11), abs=1e-12)
    field = page.locator(f"#sliders input[data-joint-value='{n - 1}']")
    field.fill("12,5")
    field.press("Enter")
    page.idle()
    assert q_shown(page)[n - 1] == pytest.approx(math.radians(12.5), abs=1e-12)
    field.fill("12;5")
    field.press("Enter")
    assert field.get_attribute("aria-invalid") == "true"
    assert "give a number" in page.text(f"#joint-{n - 1}-error")
    # a drag: one input per frame for 2 s; no object rebuilt and no shader compiled
    programs = page.get_attribute("#view", "data-programs")
    page.evaluate("performance.clearMeasures()")
    renders0 = int(page.get_attribute("#view", "data-renders"))
    ms = page.evaluate(DRAG, ["#sliders input[data-joint='1']", 120])
    page.idle()
    page.wait_for_timeout(100)
    redraw = measures(page, "acdm:slider-redraw")
    request = measures(page, "acdm:scene-request")
    moved = measures(page, "acdm:scene-draw-moved")
    built = measures(page, "acdm:scene-draw-built")
    frame = measures(page, "acdm:render")
    renders = int(page.get_attribute("#view", "data-renders")) - renders0
    api = page.get_attribute("body", "data-api")
    print(f"\n[{page.size} {example}, {api} server] slider → redraw {summary(redraw)}; "
          f"scene request {summary(request)}; draw (objects moved) {summary(moved)}; "
          f"render (WebGL and labels) {summary(frame)}; "
          f"{len(moved) / (ms / 1000):.1f} redraws/s while dragging "
          f"({renders} frames in {ms:.0f} ms)")
    assert len(redraw) == 120 and moved and not built  # every input drawn, objects reused
    assert page.get_attribute("#view", "data-programs") == programs
    assert len(moved) >= 3  # several redraws during the drag, not one at the end
    q = q_shown(page)
    assert np.allclose(page.tool()[0], robot.fkine(q)[:3, 3], atol=1e-6)
    page.shot(f"v3-slider-{example}")
    axe_clean(page, "after a drag")
    page.clean()


# -- point 7: busy, failure next to the view, retry, no double submit ----------------------

SLOW = """() => {
  const real = window.fetch;
  window.__slow = {};
  window.__calls = {};
  window.fetch = async (url, init) => {
    const path = String(url);
    window.__calls[path] = (window.__calls[path] || 0) + 1;
    const ms = window.__slow[path] || 0;
    if (ms) await new Promise((r) => setTimeout(r, ms));
    return real(url, init);
  };
}"""


def test_busy_failure_retry_and_one_solve(page: Page) -> None:
    page.evaluate(SLOW)
    page.evaluate("window.__slow['/api/scene'] = 3000; window.__slow['/api/ik'] = 1200")
    page.locator("#sliders input[data-joint='1']").evaluate(
        "(el) => { el.value = '0.5'; el.dispatchEvent(new Event('input')); }")
    page.wait_for_selector("#view-state[data-state=busy]")
    assert "updating" in page.text("#view-state")
    assert page.get_attribute("#view", "aria-busy") == "true"
    page.shot("v3-busy")
    axe_clean(page, "busy")
    page.idle()
    assert page.locator("#view-state").is_hidden()
    # Solve: one request however often it is pressed while it runs; a decimal comma
    T = acdm.load(PAPER).fkine(np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.2]))
    target_fields(page, T)
    page.locator("#ik-x").fill(f"{T[0, 3]:.9f}".replace(".", ","))
    page.locator("#ik-solve").click()
    assert page.get_attribute("#ik-solve", "aria-disabled") == "true"
    assert page.text("#ik-solve") == "Solving…"
    page.locator("#ik-solve").click(force=True)  # as a user clicks again, whatever it says
    page.locator("#ik-solve").click(force=True)
    page.wait_for_selector("#ik-result[data-success]")
    page.idle()
    assert page.evaluate("window.__calls['/api/ik']") == 1
    assert page.text("#ik-result").startswith("solved")
    assert page.get_attribute("#ik-solve", "aria-disabled") is None
    page.evaluate("window.__slow = {}")
    # a failed scene request: marked next to the view, not current, retry; cleared after
    page.route("**/api/scene", lambda route: route.fulfill(
        status=503, content_type="application/json",
        body=json.dumps({"error": {"message": "the server is busy (a test)"}})))
    before = page.tool()[0]
    page.slide(2, 0.7)
    page.wait_for_selector("#view-state[data-state=failed]")
    assert "Not current" in page.text("#view-state") and "a test" in page.text("#view-state")
    assert page.get_attribute("#view-panel", "data-current") == "false"
    assert page.locator("#view-retry").is_visible()
    assert np.allclose(page.tool()[0], before)  # the tool shown is the last one drawn
    axe_clean(page, "scene failed")
    page.shot("v3-scene-failed")
    page.unroute("**/api/scene")
    page.locator("#view-retry").click()
    page.idle()
    assert page.locator("#view-state").is_hidden()
    assert page.get_attribute("#view-panel", "data-current") == "true"
    assert q_shown(page)[2] == pytest.approx(0.7)
    # a parse error: the not-current state passes axe (no dimmed text)
    page.type_expression("R1 · R2 · (R3")
    assert page.locator("#stale").is_visible()
    axe_clean(page, "not current")
    page.shot("v3-not-current")
    page.type_expression("R1 · R2 · R3 · R4 · R5 · R6")
    assert page.locator("#stale").is_hidden()
    page.console[:] = [c for c in page.console if "status of 503" not in c]
    page.clean(expected_failures=1)  # the 503 the test answered


# -- point 6: collisions outlined in a colour no module type uses; stable type colours ----

# pixels of the collision colour (219, 0, 0) in the view (the target gizmo's red is 255, 0, 0)
RED_PIXELS = """() => {
  const src = document.querySelector('#view canvas');
  const c = document.createElement('canvas');
  c.width = src.width; c.height = src.height;
  const g = c.getContext('2d');
  g.drawImage(src, 0, 0);
  const d = g.getImageData(0, 0, c.width, c.height).data;
  let n = 0;
  for (let i = 0; i < d.length; i += 4) {
    if (Math.abs(d[i] - 219) < 10 && d[i + 1] < 12 && d[i + 2] < 12) n++;
  }
  return n;
}"""


def legend(page: Page) -> dict[str, tuple[int, ...]]:
    items: list[list[Any]] = page.locator("#legend li").evaluate_all("""(ls) => ls.map((l) =>
        [l.textContent, getComputedStyle(l.querySelector('.swatch')).backgroundColor])""")
    return {text: tuple(int(v) for v in colour[4:-1].split(",")) for text, colour in items}


def reddish(rgb: tuple[int, ...]) -> bool:
    import colorsys

    h, s, v = colorsys.rgb_to_hsv(*(c / 255 for c in rgb[:3]))
    return s > 0.45 and v > 0.3 and (h < 25 / 360 or h > 300 / 360)


def test_collisions_outlined_and_colours_stable(page: Page) -> None:
    colours: dict[str, dict[str, tuple[int, ...]]] = {}
    for name in ("arm-6dof", "scara-4dof", "improv-6dof", "paper-6dof"):
        page.example(name)
        page.wait_for_timeout(100)
        colours[name] = legend(page)
        assert not any(reddish(c) for c in colours[name].values()), (name, colours[name])
        assert page.evaluate(RED_PIXELS) == 0, name  # nothing drawn red without a collision
    for t in ("Type1", "Type2", "Type3"):  # a type's colour is the same in every robot
        shared = {colours[n][t] for n in colours if t in colours[n]}
        assert len(shared) == 1, (t, shared)
    robot = acdm.load(PAPER)
    folded = np.array([0.0, 2.6, 2.8, 0.0, 0.0, 0.0])
    for k in (1, 2):
        field = page.locator(f"#sliders input[data-joint-value='{k}']")
        field.fill(f"{math.degrees(folded[k]):.6f}")
        field.press("Enter")
        page.idle()
    pairs = sorted(sorted((c.a, c.b)) for c in robot.collisions(folded) if c.colliding)
    assert pairs and "In collision" in page.text("#collisions")
    assert page.get_attribute("#view", "data-clashing").split() == sorted(
        {n for pair in pairs for n in pair})
    page.wait_for_timeout(100)
    assert page.evaluate(RED_PIXELS) > 50  # the outline is seen
    assert "in collision (outline)" in legend(page)
    page.shot("v3-collision")
    axe_clean(page, "in collision")
    page.clean()


# -- point 9: undo and redo ----------------------------------------------------------------

def test_undo_redo_one_step_per_edit(page: Page) -> None:
    editor = page.locator("#expr")
    assert page.locator("#undo").is_disabled() and page.locator("#redo").is_disabled()
    editor.fill("")
    editor.press_sequentially("R1 · R2 · R3 · R4", delay=120)  # every prefix parses
    page.idle()
    page.wait_for_timeout(1200)  # the edit commits when typing pauses
    assert page.text("#dof") == "4 DOF" and page.locator("#undo").is_enabled()
    page.locator("#bindings select[data-instance=R1]").select_option("Type3")
    page.idle()
    page.keyboard.press("Control+z")  # the binding
    page.idle()
    assert page.locator("#bindings select[data-instance=R1]").input_value() == "Type1"
    page.locator("#undo").click()  # the whole typed expression, one step
    page.idle()
    assert editor.input_value() == "R1 · R2 · R3 · R4 · R5 · R6" and page.text("#dof") == "6 DOF"
    assert page.locator("#undo").is_disabled()  # the load is a boundary
    page.keyboard.press("Control+Shift+z")
    page.idle()
    assert editor.input_value() == "R1 · R2 · R3 · R4" and page.locator("#redo").is_enabled()
    page.locator("#redo").click()
    page.idle()
    assert page.locator("#bindings select[data-instance=R1]").input_value() == "Type3"
    assert page.locator("#redo").is_disabled()
    page.example("arm-6dof")
    assert page.locator("#undo").is_disabled() and page.locator("#redo").is_disabled()
    page.shot("v3-undo")
    page.clean()


# -- point 11: tab order, targets, keyboard camera and example menu, orbit toggle ---------

FOCUSABLE = """() => [...document.querySelectorAll(
    'a[href], button, input, select, textarea, summary, [tabindex]:not([tabindex="-1"])')]
  .filter((el) => !el.disabled && (el.offsetParent !== null || el.type === 'file')
    && !el.closest('details:not([open]) > :not(summary)') && !el.classList.contains('skip'))"""


def test_tab_order_targets_keyboard_camera_and_menu(page: Page) -> None:
    # the tab order is the order on the screen (rows top to bottom; on the phone one column)
    page.evaluate("window.scrollTo(0, 0)")
    expected = page.evaluate(f"""() => ({FOCUSABLE})().map((el) => {{
        const r = el.getBoundingClientRect();
        return [el.id || el.outerHTML.slice(0, 50), r.top + scrollY, r.left]; }})""")
    order = []
    page.locator("#example").focus()
    for _ in range(len(expected)):
        order.append(page.evaluate(
            "document.activeElement.id || document.activeElement.outerHTML.slice(0, 50)"))
        page.keyboard.press("Tab")
    page.evaluate("window.scrollTo(0, 0)")
    ids = [e[0] for e in expected]
    start = ids.index("example")
    seq = [e for e in expected[start:] if e[0] in order]
    assert [e[0] for e in seq] == order[:len(seq)], "tab order differs from the DOM's"
    if page.size == "phone":
        for (a, ya, xa), (b, yb, xb) in itertools.pairwise(seq):
            assert yb > ya - 6 or (abs(yb - ya) <= 6 and xb >= xa), (a, b, ya, yb)
    # targets of 24 × 24 px or more (a wrapped checkbox's target is its label)
    small = page.evaluate(f"""() => ({FOCUSABLE})().map((el) => {{
        const t = el.closest('label')
          || document.querySelector(`label.button[for="${{el.id}}"]`) || el;
        const r = t.getBoundingClientRect();
        return [el.id || el.outerHTML.slice(0, 60), r.width, r.height]; }})
        .filter(([, w, h]) => w < 24 || h < 24)""")
    assert not small, small
    # the camera by keyboard
    page.locator("#view").focus()
    camera = page.get_attribute("#view", "data-camera")
    page.keyboard.press("ArrowLeft")
    page.wait_for_timeout(100)
    turned = page.get_attribute("#view", "data-camera")
    assert turned != camera
    page.keyboard.press("+")
    page.wait_for_timeout(100)
    closer = [float(v) for v in page.get_attribute("#view", "data-camera").split()]
    assert np.linalg.norm(closer) < np.linalg.norm([float(v) for v in turned.split()])
    page.keyboard.press("0")
    page.wait_for_timeout(100)
    assert page.get_attribute("#view", "data-camera") == camera
    # the example menu: arrows choose, Enter opens (one load)
    loads: list[str] = []
    page.on("request", lambda r: loads.append(r.url) if "/api/examples/" in r.url else None)
    page.locator("#example").focus()
    page.keyboard.press("ArrowDown")
    page.keyboard.press("ArrowDown")
    page.wait_for_timeout(300)
    assert loads == [] and page.text("#status").startswith("paper-6dof")
    chosen = page.locator("#example").input_value()
    page.keyboard.press("Enter")
    page.idle()
    assert len(loads) == 1 and loads[0].endswith(f"/api/examples/{chosen}")
    assert page.text("#status").startswith(f"example {chosen}")
    # on the phone a swipe scrolls unless orbiting is switched on
    orbit = page.locator("#orbit")
    if page.size == "phone":
        assert orbit.get_attribute("aria-pressed") == "false"
        assert "pan-y" in page.locator("#view").evaluate("(el) => el.style.touchAction")
        orbit.click()
        assert page.locator("#view").evaluate("(el) => el.style.touchAction") == "none"
    else:
        assert orbit.get_attribute("aria-pressed") == "true"
    page.shot("v3-keyboard")
    axe_clean(page, "keyboard")
    page.clean()


# -- point 10: closed-chain labels that do not overlap -------------------------------------

@pytest.mark.parametrize("name", ["stewart-6ups", "delta"])
def test_closed_chain_labels_do_not_overlap(page: Page, name: str) -> None:
    page.example(name)
    page.wait_for_timeout(200)
    rects = page.locator(".label3d:not(.crowded)").evaluate_all("""(ls) => ls.map((l) => {
        const r = l.getBoundingClientRect(); return [r.left, r.top, r.right, r.bottom]; })""")
    every = page.locator(".label3d").count()
    print(f"\n[{page.size} {name}] {len(rects)} of {every} labels shown, none overlapping")
    assert len(rects) >= min(every, 12)  # hidden only where the view has no room left
    overlaps = [(i, j) for i in range(len(rects)) for j in range(i)
                if rects[i][0] < rects[j][2] - 0.5 and rects[j][0] < rects[i][2] - 0.5
                and rects[i][1] < rects[j][3] - 0.5 and rects[j][1] < rects[i][3] - 0.5]
    assert not overlaps, overlaps
    page.shot(f"v3-labels-{name}")
    page.clean()


# -- point 8: IK of a robot of fewer than 6 joints -----------------------------------------

def test_ik_position_only_for_a_4_joint_arm(page: Page) -> None:
    """With a server that offers the IK orientation options (v3), a 4-joint SCARA solves a
    40 mm move of its tool by aiming at the position only (*Position only*, the default
    under 6 joints); with an older server the choice is not shown."""
    page.example("scara-4dof")
    box = page.locator("#ik-orientation-box")
    if page.get_attribute("body", "data-api") != "v3":
        assert box.is_hidden()
        page.clean()
        return
    assert box.is_visible() and page.locator("#ik-orientation").input_value() == "ignore"
    page.locator("#ik-current").click()
    start = page.tool()[0]
    x = page.locator("#ik-x")
    x.fill(f"{start[0] - 40:.4f}".replace(".", ","))  # a decimal comma
    page.locator("#ik-solve").click()
    page.wait_for_selector("#ik-result[data-success]")
    page.idle()
    assert page.text("#ik-result").startswith("solved"), page.text("#ik-result")
    assert np.allclose(page.tool()[0], start - [40, 0, 0], atol=1e-3)
    page.shot("v3-ik-position-only")
    axe_clean(page, "IK options")
    page.clean()
