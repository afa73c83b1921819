"""Pictures: a robot (:func:`plot`, what ``Robot.plot()`` draws), joint plots (PNG) and
an animated stick figure (GIF)."""

from acdm.viz.animation import animate
from acdm.viz.joint_plots import plot_joints
from acdm.viz.plot import plot

__all__ = ["animate", "plot", "plot_joints"]
