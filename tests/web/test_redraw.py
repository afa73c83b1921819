"""Slider → redraw of every example the page offers (issue #28), in headless Chromium at
1280×800 and 390×844: a drag of one joint per example (a few inputs, one per frame),
every input drawn with the objects of the robot moved (none rebuilt, no shader
compiled), the tool shown where the library's FK puts it.

The timing table (30 inputs per example, the split of a move's time) is not made here
but by ``benchmarks/redraw_bench.py`` (the measures are :mod:`tests.web.redraw_measure`'s,
shared): the suite checks, the benchmark measures.
"""

from __future__ import annotations

from typing import Any

import pytest

from acdm.web.examples import list_examples
from tests.web.conftest import EXAMPLES, FLAGS
from tests.web.redraw_measure import DRAG, FRAMES, drag
from tests.web.test_e2e import SIZES, Page

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

#: This module's browser composites in Chromium's GPU process, as a browser with a GPU
#: does (the other browser tests use the cheaper software path, conftest.SOFTWARE_FLAGS).
BROWSER_FLAGS = FLAGS

#: Slider inputs per example: enough for inputs that overlap a request in flight.
MOVES = 4


def test_slider_redraw_of_every_example(browser: Any, server: str) -> None:
    """Every example at 1280×800, then the same page resized to 390×844 (its meshes
    fetched once: a fresh page would fetch the IMPROV meshes again, some 10 s)."""
    page = Page(browser, server, "desktop")
    try:
        names: list[str] = page.locator("#example option").evaluate_all(
            "(os) => os.map((o) => o.value).filter(Boolean)")
        assert names == [e["name"] for e in list_examples(EXAMPLES)]  # the menu: all
        for size in ("desktop", "phone"):
            w, h = SIZES[size]
            page.set_viewport_size({"width": w, "height": h})
            assert page.evaluate("[innerWidth, innerHeight]") == [w, h]
            for name in names:
                row = drag(page, name, MOVES)
                assert row["n"] == MOVES and row["redraw"] > 0, (size, row)
    finally:
        page.close()


CANVAS = "(() => { const c = document.querySelector('#view canvas'); " \
    "return [c.width, c.clientWidth]; })()"
# One slider input and, synchronously after it, the canvas and the view's draft flag.
MOVE = """(() => {
  const el = document.querySelector("#sliders input[data-joint='1']");
  el.value = String(Number(el.value) + 0.01 * (Number(el.max) - Number(el.min)));
  el.dispatchEvent(new Event("input"));
  const c = document.querySelector("#view canvas");
  return [c.width, c.clientWidth, document.querySelector("#view").dataset.draft];
})()"""


def test_a_drag_draws_at_one_pixel_per_css_pixel_until_the_slider_rests(
        browser: Any, server: str) -> None:
    """On a screen of pixel ratio 2 the view is drawn at 2 device pixels per CSS pixel,
    while a slider is dragged at 1 (a quarter of the pixels to shade), and at 2 again
    once it rests; a key's step is not a drag."""
    page = Page(browser, server, "phone", scale=2.0)
    try:
        page.example("paper-6dof")
        page.evaluate(FRAMES)
        width, css = page.evaluate(CANVAS)
        assert width == 2 * css and page.get_attribute("#view", "data-draft") is None
        page.evaluate(DRAG, ["#sliders input[data-joint='1']", 3])
        # at the input itself (no timer can have run in between): drawn at ratio 1
        assert page.evaluate(MOVE) == [css, css, "true"]
        page.wait_for_selector("#view:not([data-draft])", state="attached")
        page.idle()
        page.evaluate(FRAMES)
        assert page.evaluate(CANVAS) == [2 * css, css]  # at rest: full resolution
        page.locator("#sliders input[data-joint='2']").press("ArrowUp")
        page.idle()
        assert page.get_attribute("#view", "data-draft") is None  # a key: full resolution
        assert page.evaluate(CANVAS) == [2 * css, css]
        page.clean()
    finally:
        page.close()
