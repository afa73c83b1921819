"""Pictures fit for a report, measured: labels that do not overlap, axis titles with
units inside the picture, three orthogonal workspace views, GIFs of 640 pixels."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.design.evaluate import Evaluation
from acdm.design.pareto import rank
from acdm.design.report import pareto_figure
from acdm.viz.labels import overlaps
from acdm.viz.robot_plot import plot_robot, save_robot_gif
from acdm.viz.workspace import plot_workspace, sample_workspace, snap

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _texts(fig, gid: str) -> list:  # type: ignore[no-untyped-def]
    return [t for ax in fig.axes for t in ax.texts if t.get_gid() == gid]


def _inside(box, frame) -> bool:  # type: ignore[no-untyped-def]
    return box.x0 >= frame.x0 and box.x1 <= frame.x1 and box.y0 >= frame.y0 and \
        box.y1 <= frame.y1


def _evaluation(i: int, modules: int, mass: float, manip: float, margin: float) -> Evaluation:
    return Evaluation(key=f"k{i}", index=i, expression=f"e{i}", types=(), modules=modules,
                      dof=6, mass=mass, feasible=True, stage="ok", reason="",
                      manipulability=manip, torque_margin=margin)


def test_pareto_rank_labels_do_not_overlap() -> None:
    # seven designs: four at one (modules, mass) point, three at another, values close
    # together on the other axes (the search of docs/design.md has the same shape)
    front = [_evaluation(1, 6, 54.0, 2.0e-3, 0.46), _evaluation(2, 6, 54.0, 1.2e-3, 0.54),
             _evaluation(3, 6, 54.0, 0.3e-3, 0.81), _evaluation(4, 7, 54.8, 5.6e-3, 0.79),
             _evaluation(5, 7, 54.8, 2.0e-3, 0.80), _evaluation(6, 7, 54.8, 1.6e-3, 0.82),
             _evaluation(7, 7, 54.8, 0.6e-3, 0.835)]
    objectives = ["modules", "mass", "manipulability", "torque_margin"]
    fig = pareto_figure(rank(front, objectives), objectives)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    labels = _texts(fig, "rank")
    for ax in fig.axes:
        mine = [t for t in ax.texts if t.get_gid() == "rank"]
        assert mine and overlaps(mine, renderer) == []
    # designs at one point share one label: "1–3" and "4–7" on the modules–mass plot
    assert {t.get_text() for t in fig.axes[0].texts} == {"1–3", "4–7"}
    assert all(_inside(t.get_window_extent(renderer), fig.bbox) for t in labels)
    assert "mass [kg] (min)" in {ax.get_ylabel() for ax in fig.axes}


def _ur5(folder: Path) -> acdm.Robot:
    """The UR5 from its published standard D-H table: a robot without module shapes."""
    from acdm.cli.main import main

    target = folder / "ur5.yaml"
    assert main(["import", str(EXAMPLES / "ur5-standard-dh.csv"), "--convention",
                 "standard", "-o", str(target)]) == 0
    return acdm.load(target)


def test_dh_only_robot_has_every_axis_title_and_separate_labels(tmp_path: Path) -> None:
    fig = plot_robot(_ur5(tmp_path), np.zeros(6), views=("iso", "front"))
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    for axis, name in ((ax.xaxis, "x"), (ax.yaxis, "y"), (ax.zaxis, "z")):
        assert axis.label.get_text() == f"{name} [mm]"
        assert _inside(axis.label.get_window_extent(renderer), fig.bbox), name
    for a in fig.axes:
        labels = [t for t in a.texts if t.get_gid() == "module-label"]
        assert len(labels) == 6 and overlaps(labels, renderer) == []
    assert {t.get_text() for t in ax.texts if t.get_gid() == "module-label"} == {
        f"$R^{{{i}}}$" for i in range(1, 7)}


def test_workspace_is_three_orthogonal_views_with_units_and_round_sections() -> None:
    robot = acdm.load(EXAMPLES / "scara-4dof.yaml")
    ws = sample_workspace(robot, 20_000, colour_samples=2_000)
    assert ws.sections["xz"] == 0.0 and ws.sections["yz"] == 0.0  # not 5.4e-06
    assert all(v == snap(v, ws.slab) for v in ws.sections.values())
    fig = plot_workspace(robot, ws)
    views = [ax for ax in fig.axes if ax.get_title().split(" (")[0] in
             ("top view", "front view", "side view")]
    assert len(views) == 3 and all(ax.name == "rectilinear" for ax in views)
    pairs = {(ax.get_xlabel(), ax.get_ylabel()) for ax in views}
    assert pairs == {("x [mm]", "y [mm]"), ("x [mm]", "z [mm]"), ("y [mm]", "z [mm]")}
    for ax in views:
        assert ax.get_aspect() == 1.0
        assert not re.search(r"\de-\d", ax.get_title()), ax.get_title()
    front, side = (next(ax for ax in views if ax.get_title().startswith(v))
                   for v in ("front", "side"))
    assert front.get_ylim() == side.get_ylim()  # z over the same range in both views


def test_gif_is_640_pixels_with_readable_ticks(tmp_path: Path) -> None:
    from PIL import Image

    robot = acdm.load(EXAMPLES / "scara-4dof.yaml")
    q = np.array([[0.0, 0.0, 0.0, 0.0], [0.6, -1.2, 80.0, 0.0]])
    path = save_robot_gif(robot, np.array([0.0, 1.0]), q, tmp_path / "m.gif", max_frames=2)
    with Image.open(path) as im:
        assert min(im.size) >= 640 and im.n_frames == 2


def test_gif_axes_ticks_are_few_and_large() -> None:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from acdm.viz.animation import gif_axes

    fig = Figure(figsize=(6.4, 6.4), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    ax.set_xlim(-1000, 1000)
    gif_axes(ax)
    fig.canvas.draw()
    ticks = [t for t in ax.xaxis.get_ticklabels() if t.get_text()]
    assert 2 <= len(ticks) <= 5 and all(t.get_fontsize() >= 8 for t in ticks)


@pytest.mark.parametrize("value", [5.405e-06, -119.7, 0.3377])
def test_snap_moves_by_less_than_a_quarter_of_the_scale(value: float) -> None:
    assert abs(snap(value, 24.0) - value) <= 6.0
