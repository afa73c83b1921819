"""The page's tools beyond the configurator's core (issue #28, #27 point 3), in headless
Chromium at 1280×800 and 390×844: the IK solution picker, the module palette, the parts
list, the share link and the phone's two-finger orbit. Each asserts what the user sees
against the library and runs axe in the new state. Screenshots:
``tests/web/artifacts/tools-*.png``. Uses the ``Page`` of :mod:`tests.web.test_e2e`."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest

import acdm
from tests.web.conftest import PAPER, serving
from tests.web.test_e2e import Page, target_fields
from tests.web.test_v3_page import axe_clean, q_shown

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

Q = np.array([0.3, -0.5, 0.8, 1.1, -0.7, 2.0])


@pytest.fixture(scope="module")
def server(browser: Any, warmed: None) -> Iterator[str]:
    with serving(PAPER) as url:
        yield url


@pytest.fixture(params=["desktop", "phone"])
def page(request: pytest.FixtureRequest, browser: Any, server: str) -> Iterator[Page]:
    p = Page(browser, server, request.param)
    try:
        yield p
    finally:
        p.close()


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
