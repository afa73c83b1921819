"""Slider → redraw of every example the page offers (issue #28), in headless Chromium at
1280×800 and 390×844: a drag of one joint per example, every input drawn with the objects
of the robot moved (none rebuilt), the tool shown where the library's FK puts it.

The times are measured, printed and written as a table to
``tests/web/artifacts/redraw.md`` with the machine's load, not asserted (the machine and
its load decide them). Each slider move's time (the page's performance measure
``acdm:slider-redraw``: from the input to the frame that shows it) is split into

- *request*: the pose request's round trip as the browser's Resource Timing has it (from
  the fetch to the answer's last byte), of which *server* is the server's own share (its
  ``Server-Timing``: the request read, the wait for a worker, the job, the hop to the
  worker and back);
- *page wait*: from the answer's last byte to the page holding it parsed (the page's main
  thread busy with other frames);
- *draw*: the scene's objects moved (``acdm:scene-draw-moved``);
- *render*: WebGL and the labels (``acdm:render``).

What is left of a move's time is waiting: for the request in flight before it (one at a
time, the latest values win) and for the next frame.
"""

from __future__ import annotations

import math
import os
import statistics
from typing import Any

import numpy as np
import pytest

import acdm
from acdm.robots.closed import ParallelRobot
from acdm.web.examples import list_examples
from tests.web.conftest import EXAMPLES
from tests.web.test_e2e import ARTIFACTS, Page

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

#: Slider inputs per example (one per frame).
MOVES = 30

# One input per frame around the joint's value: ±5 % of its range (a closed chain stays
# near its assembly). The joint is chosen by its slider's index.
DRAG = """async ([selector, n]) => {
  const el = document.querySelector(selector);
  const lo = Number(el.min), hi = Number(el.max), q0 = Number(el.value);
  const t0 = performance.now();
  for (let k = 1; k <= n; k++) {
    const v = q0 + 0.05 * (hi - lo) * Math.sin(k / 4);
    el.value = String(Math.min(hi, Math.max(lo, v)));
    el.dispatchEvent(new Event("input"));
    await new Promise((r) => requestAnimationFrame(r));
  }
  return performance.now() - t0;
}"""

# Per /api/scene request since the last clear: its duration (fetch → last byte), the
# server's share (Server-Timing), and the page's wait from the last byte to the answer
# parsed (the matching acdm:scene-request measure's end), in ms.
REQUESTS = """() => {
  const scenes = performance.getEntriesByType("resource")
    .filter((r) => r.name.endsWith("/api/scene"));
  const marks = performance.getEntriesByName("acdm:scene-request");
  return scenes.map((r) => {
    const server = r.serverTiming.filter((t) => t.name !== "lane")
      .reduce((a, t) => a + t.duration, 0);
    const mark = marks.find((m) => m.startTime <= r.startTime + 1
      && m.startTime + m.duration >= r.responseEnd - 1);
    return [r.duration, server, mark ? mark.startTime + mark.duration - r.responseEnd : NaN];
  });
}"""


def measures(page: Page, name: str) -> list[float]:
    got: list[float] = page.evaluate(
        f"performance.getEntriesByName('{name}').map((e) => e.duration)")
    return got


def median(values: list[float]) -> float:
    finite = [v for v in values if math.isfinite(v)]
    return statistics.median(finite) if finite else math.nan


def p90(values: list[float]) -> float:
    v = sorted(x for x in values if math.isfinite(x))
    return v[min(len(v) - 1, math.ceil(0.9 * len(v)) - 1)] if v else math.nan


def drag(page: Page, name: str) -> dict[str, Any]:
    """Load example ``name``, drag one joint :data:`MOVES` times, check what is drawn
    and return the times (ms)."""
    page.example(name)
    page.wait_for_timeout(100)
    sliders = page.locator("#sliders input[type=range]")
    joint = 1 if sliders.count() > 1 else 0
    page.evaluate("performance.clearMeasures(); performance.clearResourceTimings()")
    programs = page.get_attribute("#view", "data-programs")
    ms = page.evaluate(DRAG, [f"#sliders input[data-joint='{joint}']", MOVES])
    page.idle()
    page.wait_for_timeout(100)
    redraw = measures(page, "acdm:slider-redraw")
    moved = measures(page, "acdm:scene-draw-moved")
    built = measures(page, "acdm:scene-draw-built")
    requests = page.evaluate(REQUESTS)
    assert len(redraw) == MOVES, (name, len(redraw))  # every input drawn
    assert moved and not built, name  # the robot's objects moved, none rebuilt
    assert page.get_attribute("#view", "data-programs") == programs, name  # no shader compiled
    assert requests and all(r[1] > 0 for r in requests), name  # each answer timed by the server
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    if not isinstance(robot, ParallelRobot):  # the tool where the library's FK puts it
        xyz, q = page.tool()
        ee = page.get_attribute("#tool", "data-end-effector")
        assert np.allclose(xyz, robot.fkine(q, ee)[:3, 3], atol=1e-6), name
    page.clean()
    return {"example": name, "n": len(redraw), "redraw": median(redraw), "p90": p90(redraw),
            "request": median([r[0] for r in requests]),
            "server": median([r[1] for r in requests]),
            "wait": median([r[2] for r in requests]), "draw": median(moved),
            "render": median(measures(page, "acdm:render")),
            "per_s": len(moved) / (ms / 1000)}


def table(rows: list[dict[str, Any]], size: str, load: tuple[float, float]) -> str:
    head = (f"{size}: load average {load[0]:.1f} before, {load[1]:.1f} after "
            f"({os.cpu_count()} CPUs); medians in ms unless p90\n\n"
            "| example | slider → redraw | p90 | request | of it server | page wait | draw "
            "| render | redraws/s |\n|---|---|---|---|---|---|---|---|---|\n")
    return head + "".join(
        f"| {r['example']} | {r['redraw']:.0f} | {r['p90']:.0f} | {r['request']:.1f} | "
        f"{r['server']:.1f} | {r['wait']:.1f} | {r['draw']:.1f} | {r['render']:.1f} | "
        f"{r['per_s']:.1f} |\n" for r in rows)


def test_slider_redraw_of_every_example(browser: Any, server: str) -> None:
    out: list[str] = []
    for size in ("desktop", "phone"):
        page = Page(browser, server, size)
        try:
            names: list[str] = page.locator("#example option").evaluate_all(
                "(os) => os.map((o) => o.value).filter(Boolean)")
            assert names == [e["name"] for e in list_examples(EXAMPLES)]  # the menu: all
            before = os.getloadavg()[0]
            rows = [drag(page, name) for name in names]
            out.append(table(rows, f"{size} ({page.evaluate('innerWidth')}×"
                                   f"{page.evaluate('innerHeight')})",
                             (before, os.getloadavg()[0])))
        finally:
            page.close()
    text = "\n".join(out)
    print("\n" + text)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    (ARTIFACTS / "redraw.md").write_text(text, encoding="utf-8")

