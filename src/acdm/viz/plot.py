"""``acdm.viz.plot(robot, q)``: a figure of any robot :func:`acdm.load` returns, as the
Robotics Toolbox's ``robot.plot(q)`` gives one (``Robot.plot`` calls this, through the
hook of :mod:`acdm.robots.drawing`).

A serial robot or tree is drawn at ``q`` (default: zeros) as :func:`~acdm.viz.robot_plot.
plot_robot` draws it (module shapes, joint axes, frames, labels); a closed chain is
assembled first from its actuated joint values (default: its reference assembly,
:meth:`ParallelRobot.home`) and drawn as :func:`~acdm.scene.closed.closed_scene`
sees it. The figure has an Agg canvas and is not shown: ``fig.savefig(...)``, or in a
notebook, display it.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from numpy.typing import ArrayLike

from acdm.errors import ModelError
from acdm.robots.closed import ParallelRobot
from acdm.viz.robot_plot import plot_robot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from acdm.robots.serial import Robot

__all__ = ["plot"]


def plot(robot: Robot | ParallelRobot, q: ArrayLike | None = None, *,
         views: Sequence[str] = ("iso",), frames: bool = True, labels: bool = True,
         title: str | None = None, dpi: int = 100) -> Figure:
    """A matplotlib figure of ``robot`` at ``q``, one 3D subplot per view.

    Args:
        robot: A serial robot, tree or closed chain.
        q: Joint values (rad; the length unit for D joints): all joints of a serial
            robot, the actuated ones of a closed chain; ``None``: zeros, or a closed
            chain's reference assembly.
        views: Any of ``iso``, ``front``, ``side``, ``top``.
        frames: Draw each module's frame.
        labels: Label modules with their ACDM names.
        title: Figure title (default: name and expression).
        dpi: Resolution.

    Raises:
        ModelError: An unknown view, or a closed chain that does not assemble at ``q``.

    >>> import acdm
    >>> fig = acdm.viz.plot(acdm.load("examples/paper-6dof.yaml"))
    >>> len(fig.axes)
    1
    """
    if not isinstance(robot, ParallelRobot):
        return plot_robot(robot, q, views=views, frames=frames, labels=labels, title=title,
                          dpi=dpi)
    from acdm.scene.closed import closed_scene
    from acdm.viz.faces import scene_faces

    assembly = robot.home() if q is None else robot.fkine(q)
    if not assembly.success:
        raise ModelError(f"{robot.name} cannot be assembled at these actuated values: "
                         f"{assembly.reason}")
    scene = closed_scene(robot, assembly.q)
    scene.polygons += scene_faces(scene)  # the module shapes, where it has any
    return plot_robot(robot, None, views=views, frames=frames, labels=labels, title=title,
                      dpi=dpi, scene=scene)
