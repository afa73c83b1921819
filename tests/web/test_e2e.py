"""The page in a real headless Chromium (Debian's), driven by Playwright, as a user would.

Skipped with the reason when /usr/bin/chromium or the playwright package is missing
(.ci/run installs both). ``ACDM_UPDATE_SCREENSHOT=1`` also writes the README screenshot,
docs/images/web.png.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from acdm.io.robot_file import load_description
from acdm.robot import Robot
from tests.kinematics.paper import table2
from tests.web.conftest import EXAMPLES, paper_mapping, serving

CHROMIUM = os.environ.get("ACDM_CHROMIUM", "/usr/bin/chromium")
ARM = EXAMPLES / "arm-6dof.yaml"
SCREENSHOT = Path(__file__).resolve().parents[2] / "docs" / "images" / "web.png"
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--use-gl=swiftshader", "--enable-unsafe-swiftshader"]

if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
    pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does)",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api",
                               reason="the playwright package is not installed")


@pytest.fixture(scope="module")
def browser(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Any]:
    """Chromium with a fresh profile, headless, no network of its own."""
    profile = tmp_path_factory.mktemp("chromium-profile")
    with sync_api.sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(profile), executable_path=CHROMIUM, headless=True, args=FLAGS,
            viewport={"width": 1600, "height": 1000}, timeout=60_000, accept_downloads=True)
        try:
            yield context
        finally:
            context.close()


@pytest.fixture()
def page(browser: Any, live_server: str) -> Iterator[Any]:
    """The page freshly loaded (the robot the server started with, q = 0)."""
    pg = browser.new_page()
    pg.set_default_timeout(30_000)
    try:
        pg.goto(live_server + "/")
        pg.wait_for_selector("body[data-ready=true]")
        idle(pg)
        yield pg
    finally:
        pg.close()


def robot() -> Robot:
    return Robot(load_description(paper_mapping()))


def idle(page: Any) -> None:
    """Wait until the page has no request or debounce timer in flight."""
    page.wait_for_function("document.body.dataset.pending === '0'")


def type_expression(page: Any, text: str) -> None:
    editor = page.locator("#expr")
    editor.fill("")
    editor.press_sequentially(text, delay=10)
    idle(page)


def tool_xyz(page: Any) -> list[float]:
    value: list[float] = json.loads(page.locator("#tool-xyz").get_attribute("data-xyz"))
    return value


def test_typed_paper_expression_shows_6_dof_and_table_2(page: Any) -> None:
    type_expression(page, "R1 · R2 · R3 · R4")  # R5, R6 gone for a while: their
    assert page.locator("#dof").inner_text() == "4 DOF"  # bindings must come back
    assert page.locator("table.dh tr").count() == 5
    type_expression(page, "R1 · R2 · R3 · R4 · R5 · R6")
    assert page.locator("#dof").inner_text() == "6 DOF"
    assert page.locator("#parse-error").is_hidden()
    rows = page.locator("table.dh tr").all()[1:]
    assert len(rows) == 6
    for row, (alpha, a, theta, d) in zip(rows, table2(), strict=True):
        cells = [c.inner_text() for c in row.locator("td").all()]
        shown = [float(v) for v in cells[2:6]]
        assert shown == pytest.approx([float(alpha), float(a), float(d), float(theta)],
                                      abs=1e-3)  # the paper's order: alpha, a, d, theta


def test_slider_moves_the_tool_to_the_fk_value(page: Any) -> None:
    page.wait_for_selector("#sliders input[data-joint='1']")
    before = tool_xyz(page)
    slider = page.locator("#sliders input[data-joint='1']")
    slider.evaluate("(el) => { el.value = '0.8'; el.dispatchEvent(new Event('input')); }")
    idle(page)
    q = np.array(json.loads(page.locator("#tool-xyz").get_attribute("data-q")))
    assert q[1] == pytest.approx(0.8, abs=0.01) and np.all(q[[0, 2, 3, 4, 5]] == 0)
    after = tool_xyz(page)
    assert np.allclose(after, robot().fkine(q)[:3, 3], atol=1e-6)
    assert np.linalg.norm(np.subtract(after, before)) > 100  # the tool really moved
    shown = page.locator("#tool-xyz").inner_text()
    assert f"{after[2]:.3f}" in shown


def test_broken_expression_marks_the_column(page: Any) -> None:
    type_expression(page, "R1 · R2 · (R3 × R4")
    mark = page.locator("#error-mark")
    from acdm.algebra import parse
    from acdm.errors import ParseError

    with pytest.raises(ParseError) as caught:
        parse("R1 · R2 · (R3 × R4")
    assert mark.get_attribute("data-column") == str(caught.value.column)
    assert mark.get_attribute("data-line") == "1"
    message = page.locator("#parse-error").inner_text()
    assert f"column {caught.value.column}" in message
    assert page.locator("#dof").inner_text() == ""
    page.locator("#expr").fill("R1 · R2 · R3 · R4 · R5 · R6")  # back to the paper's robot
    idle(page)
    assert page.locator("#dof").inner_text() == "6 DOF"
    assert page.locator("#error-mark").count() == 0


def test_ik_solves_a_typed_target(page: Any) -> None:
    q_goal = np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.2])
    T = robot().fkine(q_goal)
    from acdm.io.export_tree import matrix_to_rpy

    values = [*T[:3, 3], *matrix_to_rpy(T[:3, :3])]
    for key, value in zip(("x", "y", "z", "roll", "pitch", "yaw"), values, strict=True):
        page.locator(f"#ik-{key}").fill(f"{value:.9f}")
    page.locator("#ik-solve").click()
    page.wait_for_selector("#ik-result[data-success]")
    idle(page)
    assert page.locator("#ik-result").get_attribute("data-success") == "true"
    assert page.locator("#ik-result").inner_text().startswith("solved")
    assert np.allclose(tool_xyz(page), T[:3, 3], atol=1e-3)
    # out of reach: the page says so, and the pose stays
    for key, value in zip(("x", "y", "z"), (5000, 0, 0), strict=True):
        page.locator(f"#ik-{key}").fill(str(value))
    page.locator("#ik-solve").click()
    page.wait_for_selector("#ik-result[data-success=false]")
    assert page.locator("#ik-result").inner_text().startswith("not solved")
    assert np.allclose(tool_xyz(page), T[:3, 3], atol=1e-3)


def test_torque_table_marks_failing_joints(page: Any) -> None:
    page.locator("#sliders input[data-joint='1']").evaluate(
        "(el) => { el.value = String(-Math.PI / 2); el.dispatchEvent(new Event('input')); }")
    page.locator("#payload").fill("200")
    idle(page)
    failing = [r.locator("td").first.inner_text()
               for r in page.locator("#torque-table tr.fail").all()]
    from acdm.dynamics.bodies import Payload

    q = np.array(json.loads(page.locator("#tool-xyz").get_attribute("data-q")))
    assert failing == list(robot().torque_report(q, payload=Payload(200.0)).failing)
    assert failing and "over rated" in page.locator("#torque").inner_text()


def test_symbolic_equations_and_downloads(page: Any) -> None:
    page.locator("#sym-show").click()
    page.wait_for_selector("#symbolic .katex")
    assert page.locator("#symbolic .equation").count() == 7
    assert page.locator("#symbolic .katex-error").count() == 0
    for fmt, suffix in (("robot", ".yaml"), ("urdf", ".urdf"), ("mjcf", ".xml"),
                        ("report", ".md")):
        with page.expect_download() as info:
            page.locator(f"#downloads button[data-fmt={fmt}]").click()
        assert info.value.suggested_filename == f"paper-6dof{suffix}" or (
            fmt == "report" and info.value.suggested_filename == "paper-6dof-report.md")


def test_screenshot_of_a_boxed_robot(browser: Any, warmed: None, tmp_path: Path) -> None:
    """The README picture: the catalog robot with its module boxes. Written to
    docs/images/web.png when ACDM_UPDATE_SCREENSHOT=1, else to a temporary folder."""
    shot = SCREENSHOT if os.environ.get("ACDM_UPDATE_SCREENSHOT") == "1" else (
        tmp_path / "web.png")
    with serving(ARM) as url:
        pg = browser.new_page()
        try:
            pg.goto(url + "/")
            pg.wait_for_selector("body[data-ready=true]")
            for joint, value in ((1, -0.6), (2, 0.9), (4, 0.7)):
                pg.locator(f"#sliders input[data-joint='{joint}']").evaluate(
                    f"(el) => {{ el.value = '{value}'; el.dispatchEvent(new Event('input')); }}")
            pg.locator("#payload").fill("5")
            idle(pg)
            pg.wait_for_timeout(500)
            shot.parent.mkdir(parents=True, exist_ok=True)
            pg.screenshot(path=str(shot), full_page=True)
            assert pg.locator("#view canvas").count() == 1
        finally:
            pg.close()
    assert shot.stat().st_size > 10_000
