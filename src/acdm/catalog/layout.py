"""The surface layout of a box-shaped module, shared by every built-in type.

A module of envelope ``X × Y × H`` (x, y, z sizes) stands on its mount face (the
module frame's origin is the centre of that face, z up into the module). The joint
axis is the module z axis through the origin. The moving part is the top "head"
block of height ``h = min(X, H)`` (a cube of side X on a square module with H ≥ X).

====  ============  ==============================  ===================
code  face          origin (module frame)           rpy (rad)
====  ============  ==============================  ===================
1     top (default) ``(0, 0, H)``                   ``(0, 0, 0)``
2     head +x side  ``(X/2, 0, H - h/2)``           ``(0, pi/2, 0)``
3     head +y side  ``(0, Y/2, H - h/2)``           ``(0, pi/2, pi/2)``
4     head -x side  ``(-X/2, 0, H - h/2)``          ``(0, pi/2, pi)``
5     head -y side  ``(0, -Y/2, H - h/2)``          ``(0, pi/2, -pi/2)``
====  ============  ==============================  ===================

Every surface frame has z pointing out of its face. On the side faces the surface
x axis points along module -z (back towards the mount face) and y completes the
right-handed frame; on the top face the axes are the module's. All rotations are
exact multiples of π/2. See ``docs/surfaces.md`` for a picture.
"""

from __future__ import annotations

from fractions import Fraction

from acdm.algebra.ast import Kind
from acdm.catalog.parts import ModuleBody, Shape, translation
from acdm.catalog.types import Pose
from acdm.exact import Real, RealLike

__all__ = ["BOX_SURFACE_CODES", "DEFAULT_SURFACE", "box_layout", "envelope_bodies"]

#: The surface codes :func:`box_layout` produces.
BOX_SURFACE_CODES = (1, 2, 3, 4, 5)
#: The default output surface of the box layout: the top face.
DEFAULT_SURFACE = 1


def box_layout(envelope: tuple[RealLike, RealLike, RealLike]) -> tuple[tuple[int, Pose], ...]:
    """The five output surfaces of a box module of ``envelope`` (x, y, z sizes).

    Args:
        envelope: Sizes along module x, y and z, in the catalog's length unit; exact
            values give exact surface origins.

    Returns:
        ``(code, pose)`` pairs for codes 1 to 5, poses in the module frame.

    >>> dict(box_layout((146, 146, 293)))[2]
    Pose(xyz=(Real('73'), Real('0'), Real('220')), rpy=(Real('0'), Real('pi/2'), Real('0')))
    """
    x, y, height = (Real.of(v) for v in envelope)
    head = min(x, height)
    mid = height - head / 2
    zero, half = Real(0), Fraction(1, 2)
    quarter = Real(pi=half)
    return (
        (1, Pose((zero, zero, height), (zero, zero, zero))),
        (2, Pose((x * half, zero, mid), (zero, quarter, zero))),
        (3, Pose((zero, y * half, mid), (zero, quarter, quarter))),
        (4, Pose((-x * half, zero, mid), (zero, quarter, Real(pi=1)))),
        (5, Pose((zero, -y * half, mid), (zero, quarter, -quarter))),
    )


def envelope_bodies(kind: Kind, envelope: tuple[float, float, float]) -> tuple[ModuleBody, ...]:
    """The shapes of a module of ``envelope`` made of boxes (what the built-in catalog
    and a catalog file's type without ``geometry`` get).

    A joint module (R or D) is its fixed **housing** (the box of height ``H − h`` on the
    mount face, body ``joint 0``) and its moving **head** (the top block of height
    ``h = min(X, H)``, which carries the output surfaces, body ``joint 1``); a link is
    one box of the whole envelope. Each box is both the visual and the collision shape.

    >>> [(b.name, b.joint, b.collision[0].dims) for b in envelope_bodies(Kind.R, (90, 90, 181))]
    [('housing', 0, (90.0, 90.0, 91.0)), ('head', 1, (90.0, 90.0, 90.0))]
    """
    x, y, height = (float(v) for v in envelope)

    def body(name: str, joint: int, bottom: float, top: float) -> ModuleBody:
        box = Shape("box", (x, y, top - bottom), translation(0.0, 0.0, (bottom + top) / 2))
        return ModuleBody(name, joint, (box,), (box,))

    if kind is Kind.L:
        return (body("link", 0, 0.0, height),)
    head = min(x, height)
    parts = [body("housing", 0, 0.0, height - head)] if height - head > 0 else []
    return (*parts, body("head", 1, height - head, height))
