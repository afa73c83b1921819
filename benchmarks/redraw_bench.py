"""Slider → redraw of every example the page offers (issue #28): the timing table.

Headless Chromium drives the page of a live server (as ``tests/web/test_redraw.py``,
which checks the same drags with a few inputs): at 1280×800 and at 390×844, a fresh page
each, one joint of every example dragged with 30 inputs (one per frame), every input
drawn with the objects moved, and the times split as :mod:`tests.web.redraw_measure`
says (slider → redraw, its p90, the request's round trip, of it the server's share, the
page's wait for the answer, moving the objects, the render). The Markdown table goes to
stdout (and ``--out``); ``--write-docs`` puts it into ``docs/web.md`` between its
``redraw-bench`` markers.

Run from the repository with the sources on the path::

    PYTHONPATH=src python benchmarks/redraw_bench.py [--browser gpu-process|software]
        [--example NAME ...] [--moves 30] [--out FILE] [--write-docs]
"""

from __future__ import annotations

import argparse
import os
import re
import statistics
import sys
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.web.conftest import CHROMIUM, EXAMPLES, FLAGS, PAPER, SOFTWARE_FLAGS, serving  # noqa: E402
from tests.web.redraw_measure import drag, table  # noqa: E402
from tests.web.test_e2e import Page  # noqa: E402

DOCS = ROOT / "docs" / "web.md"
MARKERS = ("<!-- redraw-bench -->", "<!-- /redraw-bench -->")


def run(browser_kind: str, names: list[str] | None, moves: int,
        scale: float = 1.0) -> tuple[str, list[float]]:
    """The table of both sizes and the medians of slider → redraw over the examples."""
    from playwright.sync_api import sync_playwright

    from acdm.web.api import warm_up

    warm_up()
    flags = SOFTWARE_FLAGS if browser_kind == "software" else FLAGS
    out: list[str] = []
    medians: list[float] = []
    with sync_playwright() as p:
        # the browser first: the server's workers are forked after it (tests/web/conftest.py)
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=flags,
                                    timeout=60_000)
        try:
            with serving(PAPER) as url:
                for size in ("desktop", "phone"):
                    page = Page(browser, url, size, scale=scale)
                    try:
                        gl = page.evaluate(RENDERER)
                        offered: list[str] = page.locator("#example option").evaluate_all(
                            "(os) => os.map((o) => o.value).filter(Boolean)")
                        before = os.getloadavg()[0]
                        rows: list[dict[str, Any]] = []
                        for name in names or offered:
                            rows.append(drag(page, name, moves, settle=100))
                            print(f"{size} {name}: {rows[-1]['redraw']:.0f} ms",
                                  file=sys.stderr)
                        w, h = page.evaluate("[innerWidth, innerHeight]")
                        title = f"{size} ({w}×{h}, pixel ratio {scale:g}), WebGL: {gl}"
                        out.append(table(rows, title, (before, os.getloadavg()[0])))
                        medians.append(statistics.median(r["redraw"] for r in rows))
                    finally:
                        page.close()
        finally:
            browser.close()
    return "\n".join(out), medians


#: The WebGL renderer the page gets and whether compositing is the GPU's.
RENDERER = """() => {
  const gl = document.createElement("canvas").getContext("webgl2");
  const info = gl && gl.getExtension("WEBGL_debug_renderer_info");
  return gl ? String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER))
    : "none";
}"""


def write_docs(text: str) -> None:
    doc = DOCS.read_text(encoding="utf-8")
    start, end = MARKERS
    pattern = re.compile(re.escape(start) + ".*?" + re.escape(end), re.S)
    if not pattern.search(doc):
        raise SystemExit(f"{DOCS}: no {start} ... {end} block to replace")
    DOCS.write_text(pattern.sub(lambda _: f"{start}\n{text}\n{end}", doc), encoding="utf-8")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--browser", choices=("gpu-process", "software"), default="gpu-process",
                    help="Chromium's GPU process on SwiftShader (default) or --disable-gpu "
                         "(software compositing: every frame read back)")
    ap.add_argument("--example", action="append", help="only these examples (repeatable)")
    ap.add_argument("--moves", type=int, default=30, help="slider inputs per example")
    ap.add_argument("--scale", type=float, default=1.0,
                    help="the screen's pixel ratio (a phone's is 2-3; a drag draws at 1)")
    ap.add_argument("--out", type=Path, help="also write the table to this file")
    ap.add_argument("--write-docs", action="store_true",
                    help="put the table into docs/web.md between its redraw-bench markers")
    args = ap.parse_args(argv)
    if args.example:
        known = {p.stem for p in EXAMPLES.glob("*.yaml")}
        bad = [n for n in args.example if n not in known]
        if bad:
            ap.error(f"unknown example(s) {bad}; known: {sorted(known)}")
    t0 = time.monotonic()
    text, medians = run(args.browser, args.example, args.moves, args.scale)
    text += (f"\nMedian over the examples: desktop {medians[0]:.0f} ms, phone "
             f"{medians[1]:.0f} ms ({args.browser}, {args.moves} inputs each; the run took "
             f"{time.monotonic() - t0:.0f} s).\n")
    print(text)
    if args.out:
        args.out.write_text(text, encoding="utf-8")
    if args.write_docs:
        write_docs(text)


if __name__ == "__main__":
    main()
