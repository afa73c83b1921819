"""Pictures of motions: joint plots (PNG) and an animated stick figure (GIF)."""

from acdm.viz.animation import animate
from acdm.viz.joint_plots import plot_joints

__all__ = ["animate", "plot_joints"]
