"""Draw docs/surfaces.png: the box surface layout of acdm's built-in module types.

Usage: ``python tools/draw_surfaces.py [output.png]`` (needs matplotlib).

The picture shows the built-in Type1 module (146 × 146 × 293 mm): the housing, the
rotating head (the top cube), the joint axis, the module frame at the centre of the
mount face, and the frames of the five combination surfaces with their codes
(x red, y green, z blue; z points out of each face).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from acdm.catalog import builtin_catalog

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")


def box_faces(lo: np.ndarray, hi: np.ndarray) -> list[list[np.ndarray]]:
    """The six faces of the axis-aligned box ``lo``..``hi`` as corner lists."""
    x0, y0, z0 = lo
    x1, y1, z1 = hi
    c = np.array([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0],
                  [x0, y0, z1], [x1, y0, z1], [x1, y1, z1], [x0, y1, z1]])
    idx = [(0, 1, 2, 3), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    return [[c[i] for i in face] for face in idx]


def draw_frame(ax: plt.Axes, matrix: np.ndarray, size: float, label: str, lw: float = 2.5,
               fontsize: int = 14) -> None:
    """Draw the x, y, z axes of ``matrix`` (4×4), z longer, ``label`` beyond the z tip."""
    origin = matrix[:3, 3]
    for k in range(3):
        tip = origin + size * (1.6 if k == 2 else 1.0) * matrix[:3, k]
        ax.plot(*zip(origin, tip, strict=True), color=AXIS_COLOURS[k], lw=lw)
    ax.text(*(origin + 2.0 * size * matrix[:3, 2]), label, fontsize=fontsize,
            fontweight="bold", color="black", ha="center", va="center")


def main(out: Path) -> None:
    """Draw the picture into ``out``."""
    matplotlib.use("Agg")
    module = builtin_catalog()["Type1"]
    sx, sy, sz = module.envelope
    head = min(sx, sz)
    fig = plt.figure(figsize=(8, 9))
    ax = fig.add_subplot(projection="3d")
    housing = Poly3DCollection(box_faces(np.array([-sx / 2, -sy / 2, 0]),
                                         np.array([sx / 2, sy / 2, sz - head])),
                               facecolor="lightgrey", edgecolor="grey", alpha=0.25)
    moving = Poly3DCollection(box_faces(np.array([-sx / 2, -sy / 2, sz - head]),
                                        np.array([sx / 2, sy / 2, sz])),
                              facecolor="gold", edgecolor="darkgoldenrod", alpha=0.25)
    ax.add_collection3d(housing)
    ax.add_collection3d(moving)
    ax.plot([0, 0], [0, 0], [-70, sz + 40], "k--", lw=1)
    ax.text(0, 0, -95, "joint axis (module z)", fontsize=9, ha="center")
    draw_frame(ax, np.eye(4),
               45, "", lw=1.5)
    ax.text(70, -70, 0, "module frame\n(centre of mount face)", fontsize=9)
    for code, pose in module.surfaces:
        draw_frame(ax, pose.as_matrix(), 60, str(code))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_zlabel("z (mm)")
    lim = sz / 2 + 70
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-100, sz + 130)
    ax.set_box_aspect((1, 1, (sz + 230) / (2 * lim)))
    ax.view_init(elev=22, azim=-55)
    ax.set_title("Box surface layout (built-in Type1, 146 × 146 × 293 mm)\n"
                 "surface frames: x red, y green, z blue (out of the face); "
                 "grey: housing, gold: rotating head", fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else
         Path(__file__).resolve().parent.parent / "docs" / "surfaces.png")
