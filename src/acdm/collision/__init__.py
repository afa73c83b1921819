"""Collision checking with coal: self-collision (the adjacent rule) and obstacles.

See :mod:`acdm.collision.model` for which pairs are checked and how; ``Robot`` has thin
methods (``collisions``, ``in_collision``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.collision.model import MARGIN_M, CollisionModel, Contact, collision_model
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.collision.model": ["CollisionModel", "Contact", "MARGIN_M", "collision_model"],
    })

__all__ = ["MARGIN_M", "CollisionModel", "Contact", "collision_model"]
