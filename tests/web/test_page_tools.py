"""The page's tools beyond the configurator's core (issue #28, #27 point 3), in headless
Chromium at 1280×800 and 390×844: the IK solution picker, the module palette, the parts
list, the share link and the phone's two-finger orbit. Each asserts what the user sees
against the library and runs axe in the new state. Screenshots:
``tests/web/artifacts/tools-*.png``. Uses the ``Page`` of :mod:`tests.web.test_e2e`."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

import acdm
from tests.web.conftest import EXAMPLES, PAPER
from tests.web.test_e2e import Page, target_fields
from tests.web.test_v3_page import axe_clean, q_shown

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

Q = np.array([0.3, -0.5, 0.8, 1.1, -0.7, 2.0])


def sliders(page: Page) -> list[str]:
    values: list[str] = page.locator("#sliders input[type=range]").evaluate_all(
        "(els) => els.map((e) => e.value)")
    return values


# -- the IK solution picker ----------------------------------------------------------------

def test_picking_another_solution_moves_the_robot(page: Page) -> None:
    robot = acdm.load(PAPER)
    T = robot.fkine(Q)
    target_fields(page, T)
    page.locator("#ik-solve").click()
    page.wait_for_selector("#ik-solutions:not([hidden])")
    page.idle()
    buttons = page.locator("#ik-solutions-list button")
    assert buttons.count() == 8  # the paper's arm: 8 branches of this target
    names = buttons.evaluate_all("(bs) => bs.map((b) => b.querySelector('.solution-name')"
                                 ".textContent)")
    assert len(set(names)) == 8 and all("elbow" in n and "wrist" in n for n in names)
    before_q, before_sliders = q_shown(page), sliders(page)
    before_view = page.locator("#view canvas").first.screenshot()
    second = buttons.nth(1)
    q2 = np.array(json.loads(second.get_attribute("data-q")))
    second.click()
    page.idle()
    page.wait_for_timeout(100)
    assert second.get_attribute("aria-pressed") == "true"
    assert buttons.nth(0).get_attribute("aria-pressed") == "false"
    shown = q_shown(page)
    assert np.allclose(shown, q2, atol=1e-9) and not np.allclose(shown, before_q, atol=1e-3)
    assert sliders(page) != before_sliders
    assert page.locator("#view canvas").first.screenshot() != before_view
    # the tool stays at the target: another solution of the same pose
    xyz, q = page.tool()
    assert np.allclose(xyz, T[:3, 3], atol=1e-6)
    assert np.allclose(robot.fkine(q), T, atol=1e-6)
    page.shot("tools-ik-picker")
    axe_clean(page, "solution picker")
    # a slider moved: no solution is marked as shown any more
    page.slide(0, 0.1)
    assert buttons.evaluate_all("(bs) => bs.filter((b) => b.ariaPressed === 'true').length") == 0
    page.clean()


# -- the module palette and the parts list -------------------------------------------------

def expression(page: Page) -> str:
    value: str = page.locator("#expr").input_value()
    return value


def parts(page: Page) -> dict[str, tuple[int, str]]:
    rows = page.locator("#parts tbody tr").evaluate_all(
        "(rs) => rs.map((r) => [...r.cells].map((c) => c.textContent))")
    return {r[0]: (int(r[1]), r[2]) for r in rows}


def library_parts(robot: Any) -> tuple[dict[str, int], float]:
    counts: dict[str, int] = {}
    total = 0.0
    for i in robot.instances:
        counts[i.module_type.name] = counts.get(i.module_type.name, 0) + 1
        total += i.module_type.mass.mass_kg
    return counts, total


def test_the_palette_grows_the_expression_and_the_parts_list_follows(page: Page) -> None:
    page.example("arm-6dof")
    old = expression(page)
    assert old == "R1_2 · R2_4 · L7_2 · R3_4 · R4_2 · R5_4 · R6"
    counts, total = library_parts(acdm.load(EXAMPLES / "arm-6dof.yaml"))
    assert {k: v[0] for k, v in parts(page).items()} == counts
    assert float(page.get_attribute("#parts-total", "data-kg")) == pytest.approx(total)
    # a tap at the end: `· R8` (8: the first number the expression does not use), bound
    page.select_option("#palette-type", "Type3")
    page.locator("#palette-add").click()
    page.idle()
    assert expression(page) == old + " · R8"
    assert page.text("#dof") == "7 DOF"
    assert page.locator("#bind-R8").input_value() == "Type3"
    assert parts(page)["Type3"][0] == counts["Type3"] + 1
    grown = acdm.load({**yaml_of("arm-6dof"), "expression": old + " · R8",
                       "modules": {**yaml_of("arm-6dof")["modules"], "R8": {"type": "Type3"}}})
    assert float(page.get_attribute("#parts-total", "data-kg")) == pytest.approx(
        library_parts(grown)[1])
    # a link at the cursor, on a chosen connector, joined by `·`; then `×` for a joint
    page.locator("#expr").focus()
    page.locator("#expr").evaluate("(el) => el.setSelectionRange(4, 4)")  # after "R1_2"
    page.select_option("#palette-type", "Link100")
    page.select_option("#palette-connector", "3")
    page.locator("#palette-add").click()
    page.idle()
    assert expression(page) == "R1_2 · L9_3 · R2_4 · L7_2 · R3_4 · R4_2 · R5_4 · R6 · R8"
    page.select_option("#palette-type", "Type2")
    page.check("#palette-op-cross")
    page.locator("#expr").evaluate("(el) => el.setSelectionRange(el.value.length, el.value.length)")
    page.locator("#palette-add").click()
    page.idle()
    assert expression(page).endswith("R6 · R8 × R10")
    assert page.text("#dof") == "8 DOF"
    assert not page.locator("#stale").is_visible()
    page.shot("tools-palette")
    axe_clean(page, "palette and parts list")
    # each tap is one undo step
    page.locator("#undo").click()
    page.idle()
    assert expression(page) == "R1_2 · L9_3 · R2_4 · L7_2 · R3_4 · R4_2 · R5_4 · R6 · R8"
    page.clean()


def yaml_of(name: str) -> dict[str, Any]:
    import yaml

    data: dict[str, Any] = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text("utf-8"))
    return data


def test_the_palette_follows_cobra_connectors(page: Page) -> None:
    """IMPROV: a PowerBall's mount fits a PowerBall's output (schunk), not the flange's
    (eef), as the library's join rule says."""
    page.example("improv-6dof")
    assert parts(page)["PB21"] == (1, "3.9")
    page.select_option("#palette-type", "PB21")
    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    types = {i.name: i.module_type for i in robot.instances}
    mount = next(c for c in types["N2"].connectors if c.code is None)
    flange = next(c for c in types["L7"].connectors if c.code == 1)
    wrist = next(c for c in types["N6"].connectors if c.code == 1)
    assert not flange.joins(mount) and wrist.joins(mount)
    page.locator("#expr").evaluate(
        "(el) => { el.focus(); el.setSelectionRange(el.value.length, el.value.length); }")
    page.locator("#expr").dispatch_event("keyup")
    assert page.get_attribute("#palette-fit", "data-fits") == "false"
    assert "does not fit L7" in page.text("#palette-fit")
    axe_clean(page, "palette: a connector that does not fit")
    at = expression(page).index("N6") + 2
    page.locator("#expr").evaluate(f"(el) => el.setSelectionRange({at}, {at})")
    page.locator("#expr").dispatch_event("keyup")
    assert page.get_attribute("#palette-fit", "data-fits") == "true"
    # explicit D-H modules have no module type: their mass is unknown, the total a bound
    page.example("arm-parallel-wrist")
    n = len(acdm.load(EXAMPLES / "arm-parallel-wrist.yaml").instances)
    assert parts(page) == {"(no module type)": (n, "unknown")}
    assert page.get_attribute("#parts-total", "data-unknown") == str(n)
    assert "at least 0 kg" in page.text("#parts-total")
    page.clean()


# -- the share link ------------------------------------------------------------------------

def test_a_share_link_holds_the_robot_and_survives_reload(page: Page) -> None:
    page.example("arm-6dof")
    page.select_option("#palette-type", "Type3")
    page.locator("#palette-add").click()
    page.idle()
    page.slide(2, 0.4)
    q = q_shown(page)
    canonical = page.get_attribute("#canonical", "data-canonical")
    page.locator("#share").click()
    page.wait_for_function("location.hash.startsWith('#robot=')")
    link = page.locator("#share-url").input_value()
    assert link == page.evaluate("location.href") and "/api/" not in link
    axe_clean(page, "share link shown")
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.idle()
    assert expression(page) == "R1_2 · R2_4 · L7_2 · R3_4 · R4_2 · R5_4 · R6 · R8"
    assert page.get_attribute("#canonical", "data-canonical") == canonical
    assert np.allclose(q_shown(page), q, atol=1e-12)
    assert page.locator("#bind-R8").input_value() == "Type3"
    assert "share link" in page.text("#status")
    page.shot("tools-share-reloaded")
    # once shared, the address follows the robot: an edit, then a reload, shows the edit
    page.select_option("#palette-type", "Link100")
    page.locator("#palette-add").click()
    page.idle()
    page.wait_for_function("location.hash.length > 10")
    page.wait_for_timeout(200)
    edited = expression(page)
    assert edited.endswith("R8 · L9")
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.idle()
    assert expression(page) == edited
    # a damaged link: said so, and the first robot shown
    page.goto(page.url.split("#")[0] + "#robot=AAAA-not-deflate")
    page.reload()
    page.wait_for_selector("body[data-ready=true]")
    page.idle()
    assert "damaged" in page.text("#status")
    assert expression(page) == "R1 · R2 · R3 · R4 · R5 · R6"  # the paper's robot
    axe_clean(page, "damaged share link")
    page.clean()


# -- the phone: one finger scrolls, two fingers orbit --------------------------------------

def touches(cdp: Any, kind: str, points: list[tuple[float, float]]) -> None:
    cdp.send("Input.dispatchTouchEvent", {
        "type": kind, "touchPoints": [{"x": x, "y": y, "id": k} for k, (x, y) in
                                      enumerate(points)]})


def test_two_fingers_orbit_one_finger_scrolls(browser: Any, server: str) -> None:
    page = Page(browser, server, "phone", touch=True)
    try:
        assert page.get_attribute("#orbit", "aria-pressed") == "false"  # the phone's default
        assert page.locator("#view").evaluate("(el) => el.style.touchAction") == "pan-x pan-y"
        cdp = page.context.new_cdp_session(page.pg)
        box = page.locator("#view").bounding_box()
        cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        camera, scroll = page.get_attribute("#view", "data-camera"), page.evaluate("scrollY")
        # two fingers dragged sideways: the camera turns, the page stays
        touches(cdp, "touchStart", [(cx - 40, cy), (cx + 40, cy)])
        for k in range(1, 11):
            touches(cdp, "touchMove", [(cx - 40 + 8 * k, cy), (cx + 40 + 8 * k, cy)])
        touches(cdp, "touchEnd", [])
        page.wait_for_timeout(200)
        assert int(page.get_attribute("#view", "data-touch-orbits") or 0) >= 5
        turned = page.get_attribute("#view", "data-camera")
        assert turned != camera
        assert page.evaluate("scrollY") == scroll
        # one finger swiped up: the page scrolls, the camera stays
        touches(cdp, "touchStart", [(cx, cy + 60)])
        for k in range(1, 16):
            touches(cdp, "touchMove", [(cx, cy + 60 - 12 * k)])
        touches(cdp, "touchEnd", [])
        page.wait_for_function(f"scrollY > {scroll}")
        page.wait_for_timeout(200)
        assert page.get_attribute("#view", "data-camera") == turned
        page.shot("tools-two-finger-orbit")
        page.clean()
    finally:
        page.close()
