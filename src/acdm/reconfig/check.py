"""Is an assembly a robot? The library side of ``acdm check`` for a plan's steps.

An assembly passes when the algebra can write it (:func:`describe_assembly`), the
description is valid (:func:`acdm.description.describe`: types, surfaces, ``×``
operands, attachments, closed-chain keys) and its kinematic model builds (serial and
trees: :func:`acdm.kinematics.model.build_model`; closed chains:
:func:`acdm.parallel.build.build_closed_model`).

>>> import acdm
>>> from acdm.reconfig.assembly import assembly_of
>>> check_assembly(assembly_of(acdm.load("examples/five-bar.yaml").description)).dof
5
"""

from __future__ import annotations

from acdm.description import RobotDescription
from acdm.errors import AcdmError
from acdm.kinematics.model import build_model
from acdm.reconfig.assembly import Assembly
from acdm.reconfig.rebuild import describe_assembly

__all__ = ["check_assembly", "check_description", "is_robot"]


def check_description(description: RobotDescription) -> RobotDescription:
    """Build the kinematic model of ``description`` (raises what building raises)."""
    from acdm.algebra.structure import closes_loops

    if closes_loops(description.expression):
        from acdm.parallel.build import build_closed_model

        build_closed_model(description)
    else:
        build_model(description)
    return description


def check_assembly(a: Assembly) -> RobotDescription:
    """The checked description of ``a`` (module docstring).

    Raises:
        AcdmError: What is wrong (not writable, invalid, or no model).
    """
    return check_description(describe_assembly(a))


def is_robot(a: Assembly) -> RobotDescription | None:
    """:func:`check_assembly`, or ``None`` when ``a`` is not a valid robot."""
    if not a.modules:
        return None
    try:
        return check_assembly(a)
    except AcdmError:
        return None
