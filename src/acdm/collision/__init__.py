"""Collision checking with coal: self-collision (the adjacent rule) and obstacles.

See :mod:`acdm.collision.model` for which pairs are checked and how; ``Robot`` has thin
methods (``collisions``, ``in_collision``).
"""

from __future__ import annotations

from acdm.collision.model import MARGIN_M, CollisionModel, Contact, collision_model

__all__ = ["MARGIN_M", "CollisionModel", "Contact", "collision_model"]
