"""The page in a real headless Chromium (Debian's), driven by Playwright, as a user would,
at a desktop size (1280×800) and a phone size (390×844).

One browser and one server serve every test. Each flow asserts what the page shows
against the library, that no request failed and that the console has no error, and
writes a screenshot to ``tests/web/artifacts/`` (``ACDM_E2E_ARTIFACTS`` to change it;
gitignored). axe-core (vendored from npm in ``tests/web/vendor/axe-core``) audits the
page: no serious or critical violation.

Skipped with the reason when /usr/bin/chromium or the playwright package is missing
(.ci/run installs both). ``ACDM_UPDATE_SCREENSHOT=1`` also writes the README
screenshot, docs/images/web.png.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

import acdm
from acdm.io.export_tree import matrix_to_rpy
from acdm.web.api import Limits
from tests.kinematics.paper import table2
from tests.web.conftest import CHROMIUM, EXAMPLES, PAPER, paper_mapping, serving

HERE = Path(__file__).resolve().parent
ARTIFACTS = Path(os.environ.get("ACDM_E2E_ARTIFACTS", HERE / "artifacts"))
AXE = HERE / "vendor" / "axe-core" / "axe.min.js"
SCREENSHOT = HERE.parents[1] / "docs" / "images" / "web.png"
SIZES = {"desktop": (1280, 800), "phone": (390, 844)}

if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
    pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does)",
                allow_module_level=True)
sync_api = pytest.importorskip("playwright.sync_api",
                               reason="the playwright package is not installed")


@pytest.fixture(scope="module")
def server(browser: Any, warmed: None) -> Iterator[str]:
    """The page of the paper's robot, served after the browser started and stopped before
    it closes: the server's worker processes are forked from this process, so they hold
    the pipe to Playwright's driver, which would not exit while they live."""
    # the caps raised to 64 joints for test_symbolic_progress_and_cancel's long chain
    with serving(PAPER, Limits(seconds=60.0, modules=64, dof=64, symbolic_dof=64)) as url:
        yield url


class Page:
    """A fresh page of the live server at one size, with what went wrong recorded."""

    def __init__(self, browser: Any, url: str, size: str, *, touch: bool = False,
                 scale: float = 1.0) -> None:
        w, h = SIZES[size]
        self.size = size
        self.url = url
        self.context = browser.new_context(viewport={"width": w, "height": h},
                                           accept_downloads=True, has_touch=touch,
                                           device_scale_factor=scale)
        self.pg = self.context.new_page()
        # generous: a 64-joint robot dropped at load 13-18 took over 30 s to settle
        self.pg.set_default_timeout(60_000)
        self.console: list[str] = []
        self.failed: list[str] = []
        self.pg.on("console", lambda m: self.console.append(m.text) if m.type == "error"
                   else None)
        self.pg.on("pageerror", lambda e: self.console.append(f"exception: {e}"))
        self.pg.on("requestfailed", lambda r: self.failed.append(f"{r.url} {r.failure}"))
        self.pg.on("response", lambda r: self.failed.append(f"{r.status} {r.url}")
                   if r.status >= 400 else None)
        self.pg.goto(url + "/")
        self.pg.wait_for_selector("body[data-ready=true]")
        self.idle()

    def idle(self) -> None:
        """Wait until no request or debounce timer is in flight."""
        self.pg.wait_for_function("document.body.dataset.pending === '0'")

    def __getattr__(self, name: str) -> Any:
        return getattr(self.pg, name)

    def text(self, selector: str) -> str:
        value: str = self.pg.locator(selector).inner_text()
        return value

    def example(self, name: str) -> None:
        self.pg.select_option("#example", name)
        self.idle()

    def type_expression(self, text: str) -> None:
        editor = self.pg.locator("#expr")
        editor.fill("")
        editor.press_sequentially(text, delay=5)
        self.idle()

    def slide(self, joint: int, value: float) -> None:
        self.pg.locator(f"#sliders input[data-joint='{joint}']").evaluate(
            f"(el) => {{ el.value = '{value}'; el.dispatchEvent(new Event('input')); }}")
        self.idle()

    def drop_file(self, name: str, text: str) -> None:
        """Drop a file of ``text`` named ``name`` on the page, as a user drags one in."""
        self.pg.evaluate("""([name, text]) => {
            const dt = new DataTransfer();
            dt.items.add(new File([text], name, { type: "text/yaml" }));
            window.dispatchEvent(new DragEvent("drop", { dataTransfer: dt }));
        }""", [name, text])
        self.idle()

    def tool(self) -> tuple[np.ndarray, np.ndarray]:
        el = self.pg.locator("#tool")
        return (np.array(json.loads(el.get_attribute("data-xyz"))),
                np.array(json.loads(el.get_attribute("data-q"))))

    def shot(self, flow: str) -> Path:
        ARTIFACTS.mkdir(parents=True, exist_ok=True)
        path = ARTIFACTS / f"{flow}-{self.size}.png"
        self.pg.screenshot(path=str(path))
        return path

    def robot_in_view(self) -> None:
        """Every module's label is inside the 3D view (the camera fits the robot)."""
        view = self.pg.locator("#view").bounding_box()
        labels = self.pg.locator(".label3d").evaluate_all("""(ls) => ls.map((l) => {
            const r = l.getBoundingClientRect();
            return [r.x + r.width / 2, r.y + r.height / 2]; })""")
        assert labels
        for x, y in labels:
            assert view["x"] <= x <= view["x"] + view["width"], (x, view)
            assert view["y"] <= y <= view["y"] + view["height"], (y, view)

    def fits_the_phone(self) -> None:
        if self.size == "phone":
            self.pg.evaluate("window.scrollTo(0, 0)")  # (the view is sticky when scrolled)
            tops = [self.pg.locator(f"#{p}-panel").bounding_box()["y"]
                    for p in ("view", "motion", "edit", "analysis")]
            assert tops == sorted(tops), tops  # one column, the 3D view first
            width = self.pg.evaluate("document.documentElement.scrollWidth")
            assert width <= SIZES["phone"][0], f"the page is {width} px wide"

    def clean(self, *, expected_failures: int = 0) -> None:
        """No console error, no failed request (beyond those a flow provokes)."""
        failures = [f for f in self.failed]
        assert len(failures) == expected_failures, failures
        console = [c for c in self.console
                   if not (expected_failures and "status of 422" in c)]
        assert not console, console

    def close(self) -> None:
        self.context.close()


@pytest.fixture()
def desktop(browser: Any, server: str) -> Iterator[Page]:
    """For the flows that do not depend on the page's size."""
    p = Page(browser, server, "desktop")
    try:
        yield p
    finally:
        p.close()


def target_fields(page: Page, T: np.ndarray, degrees: bool = True) -> None:
    rpy = np.array(matrix_to_rpy(T[:3, :3]))
    values = [*T[:3, 3], *(np.degrees(rpy) if degrees else rpy)]
    for key, value in zip(("x", "y", "z", "roll", "pitch", "yaw"), values, strict=True):
        page.locator(f"#ik-{key}").fill(f"{value:.9f}")


def downloaded(download: Any, name: str, fmt: str) -> str:
    """The text of a download named ``name``: the file itself, or (servers that export
    URDF and MJCF as zips with their meshes) the zip ``NAME-fmt.zip``'s member ``name``."""
    import zipfile

    path = Path(download.path())
    if not zipfile.is_zipfile(path):
        assert download.suggested_filename == name
        return path.read_text("utf-8")
    assert download.suggested_filename == f"{Path(name).stem}-{fmt}.zip"
    with zipfile.ZipFile(path) as archive:
        return archive.read(name).decode("utf-8")


def solve(page: Page) -> str:
    page.locator("#ik-solve").click()
    page.wait_for_selector("#ik-result[data-success]")
    page.idle()
    return page.text("#ik-result")


def robot_examples() -> list[str]:
    return sorted(p.stem for p in EXAMPLES.glob("*.yaml")
                  if "expression" in (yaml.safe_load(p.read_text("utf-8")) or {}))


# -- flows ----------------------------------------------------------------------------------

def test_every_example_shows(page: Page) -> None:
    names = [o for o in page.locator("#example option").evaluate_all(
        "(os) => os.map((o) => o.value)") if o]
    assert names == robot_examples()
    for name in names:
        page.example(name)
        robot = acdm.load(EXAMPLES / f"{name}.yaml")
        assert not page.locator("#status.bad").count(), page.text("#status")
        assert page.locator("#stale").is_hidden()
        assert page.text("#status").startswith(f"example {name}: {robot.name}")
        sliders = page.locator("#sliders input[type=range]").count()
        assert sliders == robot.dof
        if robot.kind == "closed chain":
            m = robot.mobility()  # type: ignore[attr-defined]
            assert page.text("#dof") == f"mobility {m.mobility}"
        else:
            assert page.text("#dof") == f"{robot.dof} DOF"
        assert page.locator("#description").inner_text().startswith(robot.name)
        page.robot_in_view()
        page.fits_the_phone()
        if name in ("improv-6dof", "five-bar", "stewart-6ups", "torso-two-arms"):
            page.shot(f"example-{name}")
    page.clean()


def test_edit_slide_solve_export(page: Page) -> None:
    """The paper's robot: type the expression, move a slider, solve IK, download."""
    page.type_expression("R1 · R2 · R3 · R4")  # R5, R6 gone for a while: their
    assert page.text("#dof") == "4 DOF"           # bindings must come back
    page.type_expression("R1 · R2 · R3 · R4 · R5 · R6")
    assert page.text("#dof") == "6 DOF" and page.locator("#stale").is_hidden()
    page.check("input[name=angle-unit][value=rad]")
    rows = page.locator("table.dh tbody tr:not(.pose-row)").all()
    assert len(rows) == 6 and page.locator("table.dh tr.pose-row").count() == 2
    for k, (row, (alpha, a, theta, d)) in enumerate(zip(rows, table2(), strict=True)):
        cells = [c.inner_text() for c in row.locator("td").all()]
        assert cells[1] == f"R{k + 1}"  # the joint's name
        shown = [float(v) for v in cells[2:6]]  # the paper's order: alpha, a, d, theta
        assert shown == pytest.approx([float(alpha), float(a), float(d), float(theta)],
                                      abs=1e-4)
        assert float(row.locator("td").nth(2).get_attribute("title")) == pytest.approx(
            float(alpha), abs=1e-12)  # full precision on hover
    page.check("input[name=angle-unit][value=deg]")
    assert page.locator("table.dh thead").inner_text().count("(°)") == 2
    if page.size == "desktop":  # the paper's table fits its column
        assert page.locator("#dh").evaluate("(el) => el.scrollWidth <= el.clientWidth")
    before, _ = page.tool()
    page.slide(1, 0.8)
    after, q = page.tool()
    robot = acdm.load(paper_mapping())
    assert q[1] == pytest.approx(0.8, abs=0.01) and np.all(q[[0, 2, 3, 4, 5]] == 0)
    assert np.allclose(after, robot.fkine(q)[:3, 3], atol=1e-6)
    assert np.linalg.norm(after - before) > 100
    assert f"{after[2]:.1f}" in page.text("#tool")  # 0.1 mm
    assert page.text("#collisions") == "" and page.get_attribute("#view", "data-clashing") == ""
    folded = np.array([0.0, 2.6, 2.8, 0.0, 0.0, 0.0])  # the arm folded onto itself
    for k in (1, 2):
        page.slide(k, float(folded[k]))
    pairs = sorted(sorted((c.a, c.b)) for c in robot.collisions(folded) if c.colliding)
    assert pairs and "In collision" in page.text("#collisions")
    assert page.get_attribute("#view", "data-clashing").split() == sorted(
        {name for pair in pairs for name in pair})  # drawn in red
    page.shot("collision")
    for k in (1, 2):
        page.slide(k, 0.0)
    T = robot.fkine(np.array([0.3, 0.5, -0.4, 0.2, 0.6, -0.2]))
    target_fields(page, T)
    assert solve(page).startswith("solved")
    assert np.allclose(page.tool()[0], T[:3, 3], atol=1e-3)
    page.locator("#ik-x").fill("")
    assert solve(page).startswith("give a number for x")  # an empty field is not 0
    assert page.locator("#ik-x").get_attribute("aria-invalid") == "true"
    page.shot("edit-slide-solve")
    for fmt, suffix in (("robot", ".yaml"), ("urdf", ".urdf"), ("mjcf", ".xml"),
                        ("report", "-report.md")):
        with page.expect_download() as info:
            page.locator(f"#downloads button[data-fmt={fmt}]").click()
        text = downloaded(info.value, f"paper-6dof{suffix}", fmt)
        if fmt == "robot":
            again = acdm.load(yaml.safe_load(text))
            assert np.allclose(again.fkine(q), robot.fkine(q))
    page.fits_the_phone()
    page.clean()


@pytest.mark.parametrize(("name", "mobility"), [("five-bar", 2), ("stewart-6ups", 6)])
def test_closed_chains(page: Page, name: str, mobility: int) -> None:
    page.example(name)
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    m = robot.mobility()  # type: ignore[attr-defined]
    text = page.text("#mobility")
    assert f"Mobility {mobility}" in text and m.grubler.formula() in text
    assert f"rank of the constraint Jacobian: {m.rank.mobility}" in text
    assert page.locator("#closed").is_visible() and page.locator("#torque-box").is_hidden()
    page.slide(0, float(robot.home().q_actuated[0]) + (0.05 if name == "five-bar" else 15))
    assert page.text("#assembly").startswith("assembled")
    page.locator("#find-modes").click()
    page.idle()
    modes = page.locator("#mode option").count()
    assert modes >= 2
    first = page.tool()[0]
    page.select_option("#mode", "1")
    page.idle()
    assert not np.allclose(page.tool()[0], first)  # another assembly of the same values
    page.select_option("#mode", "0")
    page.idle()
    page.locator("#ik-current").click()
    assert solve(page).startswith("solved")
    page.shot(f"closed-{name}")
    assert page.locator("#downloads button[data-fmt=urdf]").is_disabled()
    with page.expect_download() as info:
        page.locator("#downloads button[data-fmt=mjcf]").click()
    assert "<weld" in downloaded(info.value, f"{name}.xml", "mjcf")
    page.fits_the_phone()
    page.clean()


def test_tree_ik_for_each_end_effector(page: Page) -> None:
    page.example("torso-two-arms")
    robot = acdm.load(EXAMPLES / "torso-two-arms.yaml")
    options = page.locator("#ee option").evaluate_all("(os) => os.map((o) => o.value)")
    assert options == list(robot.end_effectors) and len(options) == 2
    q = np.linspace(0.2, 0.6, robot.dof)
    for ee in options:
        page.select_option("#ee", ee)
        page.idle()
        assert page.locator("#tool").get_attribute("data-end-effector") == ee
        tables = page.locator("table.dh")
        assert tables.count() == 1 and tables.get_attribute("data-end-effector") == ee
        assert tables.locator("tbody tr:not(.pose-row)").count() == len(robot.dh_table(ee).rows)
        T = robot.fkine(q, ee)
        target_fields(page, T)
        assert solve(page).startswith("solved")
        assert np.allclose(page.tool()[0], T[:3, 3], atol=1e-3)
        page.locator("#sym-show").click()
        page.wait_for_selector("#sym-status:has-text('done')")
        assert page.locator("#symbolic .katex-error").count() == 0
        # A_i of each module on the way to this end effector, then T
        shown = page.locator("#symbolic .equation").evaluate_all(
            "(es) => es.map((e) => e.dataset.instance || 'T')")
        assert shown == [*robot.symbolic(end_effector=ee).names, "T"]
    page.shot("tree-ik")
    page.clean()


def test_errors_keep_the_last_valid_robot(desktop: Page) -> None:
    desktop.type_expression("R1 · R2 · (R3 × R4")
    from acdm.algebra import parse
    from acdm.errors import ParseError

    with pytest.raises(ParseError) as caught:
        parse("R1 · R2 · (R3 × R4")
    mark = desktop.locator("#error-mark")
    assert mark.get_attribute("data-column") == str(caught.value.column)
    assert f"column {caught.value.column}" in desktop.text("#parse-error")
    assert desktop.locator("#expr").get_attribute("aria-invalid") == "true"
    assert desktop.locator("#stale").is_visible() and "Not current" in desktop.text("#stale")
    assert desktop.text("#dof") == "6 DOF"  # the last valid robot is still shown
    desktop.type_expression("R1 · R2 · R3 · R4 · R5 · R6_9")  # no surface 9: binding error
    assert desktop.locator("#stale").is_visible()
    message = desktop.text("#parse-error")
    assert "surface" in message and "<mapping>" not in message and "Error" not in message
    desktop.shot("error-not-current")
    desktop.type_expression("R1 · R2 · R3 · R4 · R5 · R6")
    assert desktop.locator("#stale").is_hidden() and desktop.text("#parse-error") == ""
    desktop.clean(expected_failures=1)  # the server refused the robot with R6_9 (422)


def test_bindings_undo_reset_and_build_plan(desktop: Page) -> None:
    desktop.select_option("#bindings select[data-instance=R1]", "Type3")
    desktop.idle()
    desktop.example("arm-6dof")
    desktop.example("paper-6dof")  # bindings start again with each example
    assert desktop.locator("#bindings select[data-instance=R1]").input_value() == "Type1"
    desktop.type_expression("R1 · R2 · R3 · R4 · R5")
    assert desktop.text("#dof") == "5 DOF" and desktop.locator("#reset").is_enabled()
    desktop.locator("#diff-box summary").click()
    desktop.locator("#diff-show").click()
    desktop.idle()
    edited = paper_mapping()
    edited["expression"] = "R1 · R2 · R3 · R4 · R5"
    del edited["modules"]["R6"]
    plan = acdm.reconfiguration(paper_mapping(), edited)
    assert f"{len(plan.steps)} steps, cost {plan.cost:g}" in desktop.text("#diff-summary")
    assert desktop.locator("#diff-steps li").count() == len(plan.steps)
    desktop.locator("#undo").click()
    desktop.idle()
    assert desktop.text("#dof") == "6 DOF" and desktop.locator("#expr").input_value() == \
        "R1 · R2 · R3 · R4 · R5 · R6"
    desktop.type_expression("R1 · R2 · R3")
    desktop.locator("#reset").click()
    desktop.idle()
    assert desktop.text("#dof") == "6 DOF" and desktop.locator("#reset").is_disabled()
    desktop.shot("undo-reset-plan")
    desktop.clean()


def test_open_and_drop_a_robot_file(desktop: Page) -> None:
    desktop.set_input_files("#open-file", str(EXAMPLES / "scara-4dof.yaml"))
    desktop.idle()
    assert desktop.text("#status").startswith("opened scara-4dof.yaml: scara-4dof")
    text = (EXAMPLES / "cylindrical-5dof.yaml").read_text("utf-8")
    desktop.drop_file("mine.yaml", text)
    assert desktop.text("#status").startswith("opened mine.yaml: cylindrical-5dof")
    assert desktop.locator("#drop").is_hidden()
    desktop.clean()


def test_symbolic_progress_and_cancel(desktop: Page, server: str) -> None:
    desktop.locator("#sym-show").click()
    desktop.wait_for_selector("#sym-status:has-text('done')")
    assert desktop.locator("#symbolic .equation").count() == 7
    assert desktop.locator("#symbolic .katex-error").count() == 0
    box = desktop.locator("#symbolic .equation").last.bounding_box()
    panel = desktop.locator("#symbolic").bounding_box()
    assert box["width"] <= panel["width"] + 0.5  # T scrolls inside its box
    assert desktop.locator("#symbolic .equation").last.evaluate(
        "(el) => el.scrollWidth > el.clientWidth")  # (it is wider than the box)
    from tests.symbolic.chains import chain_mapping

    # 64 joints: T takes 2.6 s on an idle machine, so the cancel lands while it runs (32
    # joints finished in about 1 s, before the cancel, on a quiet machine)
    long = yaml.safe_dump(chain_mapping("side", 64), allow_unicode=True)
    desktop.drop_file("long.yaml", long)
    killed = desktop.request.get(server + "/api/status").json()["killed"]
    desktop.locator("#sym-show").click()
    desktop.wait_for_selector("#sym-cancel:visible")
    desktop.wait_for_selector("#sym-status:has-text('computing')")
    assert desktop.locator("#sym-progress").is_visible()
    desktop.wait_for_selector("#symbolic .equation")  # the A_i came: T is being computed
    deadline = 50
    while desktop.request.get(server + "/api/status").json()["busy"] == 0:
        deadline -= 1
        assert deadline, "T was not being computed"
        desktop.wait_for_timeout(100)
    desktop.locator("#sym-cancel").click()
    desktop.wait_for_selector("#sym-status:has-text('cancelled')")
    deadline = 50
    while desktop.request.get(server + "/api/status").json()["killed"] == killed:
        deadline -= 1
        assert deadline, "the cancelled computation was not stopped"
        desktop.wait_for_timeout(100)
    assert desktop.failed == [f"{server}/api/symbolic net::ERR_ABORTED"]  # the cancel
    desktop.failed.clear()
    desktop.clean()


def test_hover_links_terms_rows_and_the_view(desktop: Page) -> None:
    desktop.locator("#bindings tr[data-instance=R3]").hover()
    assert desktop.locator("#canonical .term[data-term=R3].hot").count() == 1
    assert desktop.locator(".label3d[data-instance=R3].hot").count() == 1
    desktop.locator("#canonical .term[data-term=R5]").hover()
    assert desktop.locator("#bindings tr[data-instance=R5].hot").count() == 1
    assert desktop.locator(".label3d.hot").count() == 1
    label = desktop.locator(".label3d[data-instance=R2]")
    assert label.inner_html() == "R<sup>2</sup>"  # the position number raised
    label.hover()  # and from the view: its term, binding row and slider
    for row in ("#canonical .term[data-term=R2]", "#bindings tr[data-instance=R2]",
                "#sliders .slider[data-instance=R2]"):
        assert desktop.locator(f"{row}.hot").count() == 1, row
    assert desktop.locator("#bindings tr.hot").count() == 1
    desktop.clean()


def test_the_page_passes_an_accessibility_audit(page: Page) -> None:
    page.locator("details:not([open]) summary").evaluate_all("(s) => s.forEach((e) => e.click())")
    page.add_script_tag(content=AXE.read_text("utf-8"))
    for name in ("paper-6dof", "five-bar"):
        page.example(name)
        result = page.evaluate("async () => await axe.run(document, {resultTypes: ['violations']})")
        bad = [(v["id"], v["impact"], [n["target"] for n in v["nodes"]][:3])
               for v in result["violations"] if v["impact"] in ("serious", "critical")]
        assert not bad, bad
    unlabelled = page.evaluate("""() => [
        ...document.querySelectorAll('input, select, textarea, button')]
        .filter((el) => el.type !== 'hidden' && !el.labels?.length && !el.getAttribute('aria-label')
                && !(el.tagName === 'BUTTON' && el.textContent.trim()))
        .map((el) => el.id || el.outerHTML.slice(0, 60))""")
    assert not unlabelled
    assert page.locator("[aria-live]").count() >= 3
    assert page.locator("#view").get_attribute("aria-labelledby") == "description"
    page.fits_the_phone()
    page.clean()


def test_the_vendored_axe_is_the_npm_one() -> None:
    lock = json.loads((HERE.parents[1] / "web" / "package-lock.json").read_text("utf-8"))
    version = lock["packages"]["node_modules/axe-core"]["version"]
    head = AXE.read_text("utf-8")[:200]
    assert re.search(rf"axe v{re.escape(version)}\b", head), head


def test_readme_screenshot(browser: Any, server: str) -> None:
    """The README picture: the IMPROV arm at its first pose. Written to
    docs/images/web.png when ACDM_UPDATE_SCREENSHOT=1, else to the artifacts."""
    p = Page(browser, server, "desktop")
    try:
        p.example("improv-6dof")
        p.locator("#payload").fill("2")
        p.idle()
        p.locator("#payload").blur()
        p.evaluate("window.scrollTo(0, 0)")  # (filling the payload scrolled to it)
        p.wait_for_timeout(300)
        shot = p.shot("readme")
        if os.environ.get("ACDM_UPDATE_SCREENSHOT") == "1":
            SCREENSHOT.write_bytes(shot.read_bytes())
        assert shot.stat().st_size > 10_000 and p.locator("#view canvas").count() == 1
        p.clean()
    finally:
        p.close()
