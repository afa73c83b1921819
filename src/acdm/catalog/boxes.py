"""Module envelopes as boxes: where each module's box is, and its colour.

A catalog module is a box of its envelope ``X × Y × H`` standing on its mount face
(the module frame's origin is the centre of that face, z into the module;
``docs/surfaces.md``). Pictures draw a **joint module in two parts**: the housing
(height ``H − h``, fixed to the mount frame) and the moving head (the top block of
height ``h = min(X, H)``, which carries the output surfaces and moves with the joint);
a displacement joint also gets a thin rail from the housing to the head. A link is
one box in its module frame. Only modules whose surfaces are the box layout of their
envelope are drawn as boxes; modules with other (explicit) geometry and explicit-D-H
instances are drawn as sticks between frame origins with cylinders on the joint axes.

>>> corners = box_corners((2.0, 2.0, 4.0), np.eye(4))
>>> corners.shape, float(corners[:, 2].min()), float(corners[:, 2].max())
((8, 3), 0.0, 4.0)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.layout import box_layout
from acdm.catalog.types import ModuleType

__all__ = ["KIND_COLOURS", "PALETTE", "BoxPart", "box_corners", "box_faces", "has_box_layout",
           "module_parts", "type_colours"]

#: Colours (RGB, 0–1) given to module types in order of first use.
PALETTE: tuple[tuple[float, float, float], ...] = (
    (0.122, 0.466, 0.706), (1.000, 0.498, 0.055), (0.173, 0.627, 0.173),
    (0.580, 0.404, 0.741), (0.839, 0.153, 0.157), (0.549, 0.337, 0.294),
    (0.890, 0.467, 0.761), (0.498, 0.498, 0.498), (0.737, 0.741, 0.133),
    (0.090, 0.745, 0.812),
)
#: Colours of instances without a module type, by kind.
KIND_COLOURS = {"R": (0.35, 0.35, 0.40), "D": (0.55, 0.45, 0.30), "L": (0.60, 0.60, 0.60),
                "N": (0.45, 0.40, 0.50)}


def type_colours(type_names: list[str]) -> dict[str, tuple[float, float, float]]:
    """A colour per distinct type name, in order of first appearance (deterministic).

    >>> type_colours(["Type1", "Type2", "Type1"])["Type2"] == PALETTE[1]
    True
    """
    out: dict[str, tuple[float, float, float]] = {}
    for name in type_names:
        if name not in out:
            out[name] = PALETTE[len(out) % len(PALETTE)]
    return out


def has_box_layout(mt: ModuleType) -> bool:
    """Whether every surface of ``mt`` is the box-layout surface of its envelope (so the
    envelope box is where the module really is).

    >>> from acdm.catalog import builtin_catalog
    >>> has_box_layout(builtin_catalog()["Type1"])
    True
    """
    try:
        layout = dict(box_layout((mt.envelope[0], mt.envelope[1], mt.envelope[2])))
    except (TypeError, ValueError):  # pragma: no cover - envelopes are finite floats
        return False
    for code, pose in mt.surfaces:
        ref = layout.get(code)
        if ref is None or not np.allclose(pose.as_matrix(), ref.as_matrix(), atol=1e-9 * max(
                mt.envelope)):
            return False
    return True


@dataclass(frozen=True)
class BoxPart:
    """One box of a module picture.

    Attributes:
        size: Full sizes (x, y, z) in the robot's length unit.
        centre: Box centre in its frame.
        moving: True when the box is in the frame after the joint (the head), False
            when it is fixed to the mount frame (the housing).
        role: ``"housing"``, ``"head"``, ``"rail"`` or ``"link"``.
    """

    size: tuple[float, float, float]
    centre: tuple[float, float, float]
    moving: bool
    role: str


def module_parts(mt: ModuleType, unit: str, q: float = 0.0) -> tuple[BoxPart, ...]:
    """The boxes of a module of type ``mt`` in the robot length ``unit``.

    Housing and rail are in the mount frame; the head is in the moving frame (after
    the joint), so a displacement joint's rail depends on ``q`` (its length: ``q`` plus
    the gap at ``q = 0``, which is zero).

    >>> from acdm.catalog import builtin_catalog
    >>> [p.role for p in module_parts(builtin_catalog()["Linear150"], "mm", 50.0)]
    ['housing', 'rail', 'head']
    """
    m = mt.in_length_unit(unit)
    x, y, h = m.envelope
    if m.joint is None:
        return (BoxPart((x, y, h), (0.0, 0.0, h / 2), False, "link"),)
    head = min(x, h)
    parts = [BoxPart((x, y, h - head), (0.0, 0.0, (h - head) / 2), False, "housing")]
    if m.kind.value == "D" and q > 0:
        w = min(x, y) / 4
        parts.append(BoxPart((w, w, q), (0.0, 0.0, h - head + q / 2), False, "rail"))
    parts.append(BoxPart((x, y, head), (0.0, 0.0, h - head / 2), True, "head"))
    return tuple(p for p in parts if min(p.size) > 0)


def box_corners(size: tuple[float, float, float], T: NDArray[np.float64],
                centre: tuple[float, float, float] | None = None) -> NDArray[np.float64]:
    """The 8 corners (``(8, 3)``) of a box of ``size`` centred on ``centre`` (default
    ``(0, 0, size_z/2)``: standing on the frame's xy plane), moved by ``T``."""
    sx, sy, sz = size
    c = np.array(centre if centre is not None else (0.0, 0.0, sz / 2))
    signs = np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], float)
    local = c + signs * np.array([sx, sy, sz]) / 2
    return np.asarray(local @ T[:3, :3].T + T[:3, 3], dtype=np.float64)


#: Corner indices of the six faces of :func:`box_corners`.
_FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))


def box_faces(corners: NDArray[np.float64]) -> list[NDArray[np.float64]]:
    """The six faces (each ``(4, 3)``) of a box from its :func:`box_corners`."""
    return [corners[list(face)] for face in _FACES]
