"""Where :meth:`RobotBase.plot <acdm.robots.base.RobotBase.plot>` finds its drawing.

The robots sit below the pictures in the layers (docs/architecture.md): nothing in
:mod:`acdm.robots` may import :mod:`acdm.viz`. So ``Robot.plot()`` draws through a
hook: the package above both, :mod:`acdm` (whose ``__init__`` runs before any
``acdm.robots`` module is imported), registers a function that imports
:func:`acdm.viz.plot.plot` when it is first called. Imports stay one-way (``acdm`` →
``acdm.viz`` → ``acdm.robots``), ``import acdm`` loads no matplotlib, and a caller may
register a drawing of its own (:func:`set_plotter`).

>>> import acdm
>>> callable(plotter())
True
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from acdm.errors import ModelError

__all__ = ["Plotter", "plotter", "set_plotter"]

#: ``plotter(robot, q, **options)`` → a matplotlib ``Figure``.
Plotter = Callable[..., Any]

_REGISTERED: dict[str, Plotter] = {}


def set_plotter(draw: Plotter) -> None:
    """Make ``draw`` the function :meth:`RobotBase.plot` calls (the last one set wins)."""
    _REGISTERED["plot"] = draw


def plotter() -> Plotter:
    """The registered drawing function.

    Raises:
        ModelError: When none is registered (only if :mod:`acdm` was bypassed).
    """
    try:
        return _REGISTERED["plot"]
    except KeyError:
        raise ModelError("no robot drawing is registered; import acdm (it registers "
                         "acdm.viz.plot.plot) or call acdm.robots.drawing.set_plotter"
                         ) from None
