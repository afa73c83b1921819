"""acdm: Algebraic Configuration Description Method for modular reconfigurable robots.

>>> import acdm
>>> acdm.parse("R1 · (R2 × R3) · L4").dof
3
>>> robot = acdm.load("examples/paper-6dof.yaml")  # doctest: +SKIP
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import os
    from collections.abc import Mapping, Sequence
    from typing import Any

    from acdm.algebra.parser import parse
    from acdm.catalog.types import Catalog
    from acdm.reconfig.api import Reconfiguration
    from acdm.robots.closed import ParallelRobot
    from acdm.robots.serial import Robot
    from acdm.robots.urdf_robot import UrdfRobot

__all__ = ["ParallelRobot", "Robot", "import_urdf", "load", "load_catalog", "parse",
           "reconfiguration"]


def load(source: str | os.PathLike[str] | Mapping[str, Any], *,
         allow_paths: Sequence[str | os.PathLike[str]] = (),
         strict: bool = False) -> Robot | ParallelRobot:
    """Load a robot from a robot file (YAML/JSON path, YAML text), a mapping, or a URDF
    file (see :func:`acdm.robots.dispatch.load`, the one place that decides).

    The catalogs a robot file names must be in its folder or below, or in a folder of
    ``allow_paths`` (the command line's ``--allow-path DIR``).

    Returns a :class:`~acdm.robots.serial.Robot` (serial or tree), or a
    :class:`~acdm.robots.closed.ParallelRobot` when the expression closes loops
    (``B · (C1 + … + Ck) · P``).

    A module type with physically inconsistent data (IMPROV's ``L5``) is used as given
    with a :class:`~acdm.errors.ModuleDataWarning`; ``strict=True`` (the command line's
    ``--strict``) refuses it.

    Raises:
        RobotFileError: invalid content, with the key path and line (and, if ``strict``,
            a module type with physically inconsistent data).
        CatalogError: an invalid user catalog named by the file.
    """
    from acdm.robots.dispatch import load as load_robot

    if not strict:
        return load_robot(source, allow_paths=allow_paths)
    import warnings

    from acdm.errors import ModuleDataWarning

    with warnings.catch_warnings():
        warnings.simplefilter("error", ModuleDataWarning)
        return load_robot(source, allow_paths=allow_paths)


def load_catalog(source: str | os.PathLike[str] | Mapping[str, Any], *,
                 base: Catalog | None = None, strict: bool = False) -> Catalog:
    """Read a module catalog: an acdm catalog file (YAML or JSON) or a CoBRA / Timor
    module database (``modules.json``), told apart by content, merged over ``base``
    (default: the built-in catalog; ``Catalog()`` for the file's types alone). See
    :func:`acdm.catalog.user.load_catalog`. A module with physically inconsistent data
    (IMPROV's ``L5``: an inertia breaking the triangle inequality) is kept as given
    (``ModuleType.defect``); ``strict=True`` refuses it.

    Raises:
        CatalogError: invalid content, with the key path (and line).
    """
    from acdm.catalog.user import load_catalog as load_file

    return load_file(source, base=base, strict=strict)


def import_urdf(source: str | os.PathLike[str], *, text: str | None = None,
                mimic: str = "error",
                package_paths: Sequence[str | os.PathLike[str]] = ()) -> UrdfRobot:
    """Read a URDF file into an acdm robot, with the link and joint maps and the notes of
    the import; ``package_paths``: folders for ``package://`` meshes, before
    ``ROS_PACKAGE_PATH`` (see :func:`acdm.robots.urdf_robot.import_urdf`)."""
    from acdm.robots.urdf_robot import import_urdf as import_robot

    return import_robot(source, text=text, mimic=mimic, package_paths=package_paths)


def reconfiguration(a: Any, b: Any, *, costs: Any = None, collisions: bool = True,
                    inventory: Any = None) -> Reconfiguration:
    """The cheapest build plan from robot ``a`` to robot ``b`` (robots, descriptions, robot
    files, YAML text or mappings): see :func:`acdm.reconfig.api.reconfiguration` and
    docs/reconfiguration.md.

    Raises:
        RobotFileError: A robot file is invalid (with the key path and line).
        ModelError: A bad cost, or an inventory that lacks modules B needs.
    """
    import os
    from collections.abc import Mapping

    from acdm.io.robot_file import load_description
    from acdm.reconfig.api import reconfiguration as _plan

    def read(x: Any) -> Any:
        return load_description(x) if isinstance(x, str | os.PathLike | Mapping) else x

    return _plan(read(a), read(b), costs=costs, collisions=collisions, inventory=inventory)


def __getattr__(name: str) -> Any:
    # Lazy: ``import acdm`` stays fast; lark, numpy, pydantic and sympy load on first use.
    if name == "parse":
        from acdm.algebra.parser import parse

        return parse
    if name == "Robot":
        from acdm.robots.serial import Robot

        return Robot
    if name == "ParallelRobot":
        from acdm.robots.closed import ParallelRobot

        return ParallelRobot
    raise AttributeError(f"module 'acdm' has no attribute {name!r}")


def __dir__() -> list[str]:
    """The public names (``dir(acdm)``): the API of :data:`__all__`, not the helpers this
    module imports."""
    return sorted(__all__)


def _plot(robot: Any, q: Any = None, **options: Any) -> Any:
    """``Robot.plot``'s drawing: :func:`acdm.viz.plot.plot`, imported when first used.
    The package above both layers wires them (:mod:`acdm.robots.drawing`)."""
    from acdm.viz.plot import plot

    return plot(robot, q, **options)


def _register_plot() -> None:
    from acdm.robots.drawing import set_plotter

    set_plotter(_plot)


_register_plot()
