"""The panels of a plan's pictures: one drawing (``_draw_panel``) for the strip and the
per-step pictures, one common box around every drawn robot."""

from __future__ import annotations

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

import acdm
from acdm.viz.plan_strip import _common_bounds, _draw_panel, _scene
from tests.cli.conftest import EXAMPLES


def _axes() -> object:
    fig = Figure()
    FigureCanvasAgg(fig)
    return fig.add_subplot(1, 1, 1, projection="3d")


def test_a_panel_without_a_robot_says_why() -> None:
    empty, closed = _axes(), _axes()
    _draw_panel(empty, None, None, "mm", None)
    five_bar = acdm.load(EXAMPLES / "five-bar.yaml").description
    assert _scene(five_bar) is None  # a closed chain is not drawn
    _draw_panel(closed, None, five_bar, "mm", None)
    assert [t.get_text() for t in empty.texts] == ["nothing on the base"]  # type: ignore[attr-defined]
    assert [t.get_text() for t in closed.texts] == ["closed chain\n(not drawn)"]  # type: ignore[attr-defined]


def test_a_drawn_panel_uses_the_common_box() -> None:
    small = _scene(acdm.load(EXAMPLES / "scara-4dof.yaml").description)
    large = _scene(acdm.load(EXAMPLES / "paper-6dof.yaml").description)
    assert small is not None and large is not None
    bounds = _common_bounds([small, None, large])
    assert bounds is not None
    pts = np.concatenate([small.points(), large.points()])
    np.testing.assert_array_equal(bounds, [pts.min(axis=0), pts.max(axis=0)])
    assert _common_bounds([None, None]) is None
    ax = _axes()
    _draw_panel(ax, small, None, "mm", bounds)
    texts = [t.get_text() for t in ax.texts]  # type: ignore[attr-defined]
    assert "nothing on the base" not in texts and "$R^{4}$" in texts  # labelled
    lo, hi = ax.get_xlim()  # type: ignore[attr-defined]
    assert lo <= bounds[0, 0] and hi >= bounds[1, 0]  # the large robot's box, not the small's
