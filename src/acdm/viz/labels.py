"""Labels that do not overlap: each text placed beside its point, in the first of a ring
of nearby spots where it covers no label placed before it (a leader line when it had to
move away).

A greedy placement in display space, written here rather than taken from a library:
adjustText, the usual choice, iterates repulsions and needs an extra dependency, while
a few dozen labels (ranks on a Pareto plot, module names on a robot) only need the
first free spot of a short list, which is deterministic and fast.

Every placed text has the ``gid`` given (default ``"label"``), so tests and callers can
find them again. :func:`fit_axis_titles` keeps a 3D axes' titles inside its figure.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = ["fit_axis_titles", "overlaps", "place_labels", "projected"]

#: Distances (points) of the candidate spots from the point, nearest first.
RADII = (5.0, 11.0, 18.0, 27.0, 38.0, 52.0)
#: Directions of the candidate spots (degrees, counter-clockwise from +x), the
#: upper right first as a reader expects it.
ANGLES = (45, 135, -45, -135, 90, 0, 180, -90, 22, 158, -22, -158, 68, 112, -68, -112)


def place_labels(ax: Any, xy: ArrayLike, texts: Sequence[str], *, fontsize: float = 8,
                 gid: str = "label", box: bool = True, **text_kw: Any) -> list[Any]:
    """Write ``texts[i]`` next to the point ``xy[i]`` (``ax``'s data coordinates; for
    a 3D axes, the projected 2D coordinates of :func:`projected`) without overlapping
    the labels placed before it, nor leaving the figure.

    Args:
        ax: A matplotlib axes on a figure with a canvas (Agg).
        xy: ``(n, 2)`` anchor points.
        texts: ``n`` texts, in order of importance (the first get the nearest spots).
        fontsize: Points.
        gid: The ``gid`` of every text made.
        box: A white, half-transparent box behind each text.
        text_kw: Passed to :meth:`Axes.annotate`.

    Returns:
        The annotation artists, in the order of ``texts``.
    """
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    anchors = np.asarray(xy, dtype=np.float64).reshape(-1, 2)
    frame = fig.bbox
    placed: list[Any] = []
    boxes: list[Any] = []
    style = {"boxstyle": "round,pad=0.12", "fc": "white", "ec": "none", "alpha": 0.75}
    leader = {"arrowstyle": "-", "lw": 0.5, "color": "0.35", "shrinkA": 0, "shrinkB": 2}
    for (x, y), text in zip(anchors, texts, strict=True):
        best, best_cost, best_extent = None, math.inf, None
        for radius in RADII:
            for angle in ANGLES:
                dx = radius * math.cos(math.radians(angle))
                dy = radius * math.sin(math.radians(angle))
                ha = "left" if dx > 0.5 else "right" if dx < -0.5 else "center"
                va = "bottom" if dy > 0.5 else "top" if dy < -0.5 else "center"
                art = ax.annotate(text, (x, y), xytext=(dx, dy), textcoords="offset points",
                                  fontsize=fontsize, ha=ha, va=va, gid=gid, zorder=20,
                                  bbox=style if box else None, annotation_clip=False,
                                  arrowprops=leader if radius > RADII[1] else None, **text_kw)
                extent = _text_extent(art, renderer)
                cost = sum(_area(extent, b) for b in boxes) + 4 * (
                    extent.width * extent.height - _area(extent, frame))
                if cost < best_cost:
                    if best is not None:
                        best.remove()
                    best, best_cost, best_extent = art, cost, extent
                else:
                    art.remove()
                if best_cost == 0:
                    break
            if best_cost == 0:
                break
        placed.append(best)
        boxes.append(best_extent)
    return placed


def projected(ax: Any, points: ArrayLike) -> np.ndarray:
    """``(n, 3)`` points of a 3D axes as its projected 2D coordinates (the ``xy`` of
    :func:`place_labels`), for the axes' current limits and view."""
    from mpl_toolkits.mplot3d import proj3d

    p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    x, y, _ = proj3d.proj_transform(p[:, 0], p[:, 1], p[:, 2], ax.get_proj())
    return np.column_stack([x, y])


def overlaps(artists: Sequence[Any], renderer: Any, *, margin: float = 0.0
             ) -> list[tuple[int, int]]:
    """The pairs ``(i, j)`` of ``artists`` whose drawn boxes overlap by more than
    ``margin`` pixels each way (for tests and checks)."""
    boxes = [_text_extent(a, renderer) for a in artists]
    return [(i, j) for i in range(len(boxes)) for j in range(i + 1, len(boxes))
            if min(boxes[i].x1, boxes[j].x1) - max(boxes[i].x0, boxes[j].x0) > margin
            and min(boxes[i].y1, boxes[j].y1) - max(boxes[i].y0, boxes[j].y0) > margin]


def fit_axis_titles(fig: Any, *, zoom: float = 1.0, tries: int = 4) -> None:
    """Shrink each 3D axes of ``fig`` (its box drawn at ``zoom``) until its x, y and z
    axis titles lie inside the figure (a flat robot's box pushes the z title off the
    side); one layout, without painting, per try."""
    renderer = fig.canvas.get_renderer()
    zooms = {id(ax): zoom for ax in fig.axes if hasattr(ax, "zaxis")}
    for _ in range(tries):
        fig.draw_without_rendering()  # lays out the axes and their titles, paints nothing
        outside = [ax for ax in fig.axes if id(ax) in zooms and not all(
            _inside(a.label.get_window_extent(renderer), fig.bbox)
            for a in (ax.xaxis, ax.yaxis, ax.zaxis) if a.label.get_text())]
        if not outside:
            return
        for ax in outside:
            zooms[id(ax)] *= 0.88  # the box's proportions stay; set_box_aspect normalises
            ax.set_box_aspect(ax.get_box_aspect(), zoom=zooms[id(ax)])


def _inside(box: Any, frame: Any) -> bool:
    return bool(box.x0 >= frame.x0 and box.x1 <= frame.x1 and box.y0 >= frame.y0
                and box.y1 <= frame.y1)


def _text_extent(art: Any, renderer: Any) -> Any:
    """The box of an annotation's text (and its background box), not of its leader."""
    from matplotlib.text import Text

    art.update_positions(renderer)  # where its offset puts the text (done at draw time)
    return Text.get_window_extent(art, renderer)


def _area(a: Any, b: Any) -> float:
    """Area (pixels²) of the intersection of two bounding boxes."""
    w = min(a.x1, b.x1) - max(a.x0, b.x0)
    h = min(a.y1, b.y1) - max(a.y0, b.y0)
    return max(w, 0.0) * max(h, 0.0)
