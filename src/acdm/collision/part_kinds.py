"""The kinds of convex parts (:mod:`acdm.collision.parts`, :mod:`acdm.collision.gjk`), in
a module of their own so that describing parts imports no compiled kernel (and numba
only when a check runs: the command line loads no kernel it does not use)."""

from __future__ import annotations

__all__ = ["PART_BOX", "PART_CYLINDER", "PART_HULL", "PART_SPHERE"]

#: Part kinds: box (half sizes), sphere (radius), cylinder (radius, half length along
#: z), the convex hull of vertices.
PART_BOX, PART_SPHERE, PART_CYLINDER, PART_HULL = 0, 1, 2, 3
