"""Colours of module types in pictures and exported files (materials).

>>> type_colours(["Type1", "Type2", "Type1"])["Type2"] == PALETTE[1]
True
"""

from __future__ import annotations

__all__ = ["KIND_COLOURS", "PALETTE", "type_colours"]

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
    """A colour per distinct type name, in order of first appearance (deterministic)."""
    out: dict[str, tuple[float, float, float]] = {}
    for name in type_names:
        if name not in out:
            out[name] = PALETTE[len(out) % len(PALETTE)]
    return out
