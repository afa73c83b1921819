"""``Robot.plot(q)`` (the Robotics Toolbox's name) draws through the hook that the
top-level package registers, so the robots layer imports nothing of the pictures."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import matplotlib
import numpy as np
import pytest
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Line3D, Poly3DCollection

import acdm
from acdm.errors import ModelError
from acdm.robots import drawing

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
SRC = Path(__file__).resolve().parents[2] / "src"


def _drawn(fig: Figure) -> tuple[int, int, set[str]]:
    """Module shapes (polygon collections), lines, and the module labels of a figure."""
    ax = fig.axes[0]
    polys = sum(isinstance(c, Poly3DCollection) for c in ax.collections)
    lines = sum(isinstance(line, Line3D) for line in ax.lines)
    labels = {t.get_text() for t in ax.texts if t.get_gid() == "module-label"}
    return polys, lines, labels


def test_robot_plot_returns_a_figure_with_the_robot_drawn() -> None:
    matplotlib.use("Agg")
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    fig = robot.plot(np.array([0.3, 0.5, -0.4, 0.0, 0.6, 0.0]))
    assert isinstance(fig, Figure) and fig.canvas.get_width_height() == (450, 490)
    polys, lines, labels = _drawn(fig)
    assert polys >= 1 and lines >= 6 * 3  # module shapes; joint axes and x/y/z frames
    assert labels == {f"$R^{{{i}}}$" for i in range(1, 7)}
    # the same picture as acdm.viz.plot's, which it calls
    again = acdm.viz.plot(robot, np.array([0.3, 0.5, -0.4, 0.0, 0.6, 0.0]))
    assert _drawn(again) == (polys, lines, labels)


def test_the_pose_changes_the_picture() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    a = robot.plot(np.zeros(6), views=("front",), labels=False, frames=False)
    b = robot.plot(np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0]), views=("front",), labels=False,
                   frames=False)
    ya, yb = (np.concatenate([np.asarray(line.get_data_3d()).T for line in f.axes[0].lines])
              for f in (a, b))
    assert not np.allclose(ya, yb)


def test_closed_chain_plot_is_assembled_first() -> None:
    robot = acdm.load(EXAMPLES / "five-bar.yaml")
    fig = robot.plot(views=("top",))
    _, lines, labels = _drawn(fig)
    assert lines > 0 and len(labels) == len(robot.instances)
    with pytest.raises(ModelError, match="cannot be assembled"):
        robot.plot(np.array([3.1, 0.0]))


def test_a_bad_view_is_a_clear_error() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    with pytest.raises(ModelError, match="unknown view 'back'; views: iso, front"):
        robot.plot(views=("back",))


def test_the_hook_is_the_registered_function() -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    before = drawing.plotter()
    calls: list[tuple[object, object]] = []
    drawing.set_plotter(lambda r, q, **kw: calls.append((r, q)) or "drawn")
    try:
        assert robot.plot("Q") == "drawn" and calls == [(robot, "Q")]
    finally:
        drawing.set_plotter(before)
    drawing._REGISTERED.clear()
    try:
        with pytest.raises(ModelError, match="no robot drawing is registered"):
            robot.plot()
    finally:
        drawing.set_plotter(before)


def test_import_acdm_loads_no_matplotlib() -> None:
    code = "import sys, acdm; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env={"PYTHONPATH": str(SRC)}, check=True, timeout=60)
    assert out.stdout.strip() == "False"
