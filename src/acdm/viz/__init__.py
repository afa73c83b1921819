"""Pictures: a robot (:func:`plot`, what ``Robot.plot()`` draws), joint plots (PNG) and
an animated stick figure (GIF)."""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.viz.animation import animate
    from acdm.viz.joint_plots import plot_joints
    from acdm.viz.plot import plot
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.viz.animation": ["animate"],
        "acdm.viz.joint_plots": ["plot_joints"],
        "acdm.viz.plot": ["plot"],
    })

__all__ = ["animate", "plot", "plot_joints"]
