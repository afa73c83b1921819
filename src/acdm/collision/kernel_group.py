"""The collision kernels as one group compiled together
(:mod:`acdm.kinematics.kernels.warm`); importing this module compiles nothing.

>>> GROUP.modules
('acdm.collision.kernel', 'acdm.collision.segment')
"""

from __future__ import annotations

from acdm.kinematics.kernels.warm import Group

__all__ = ["GROUP"]

#: The compiled broad phase of :mod:`acdm.collision.kernel` and the path check of
#: :mod:`acdm.collision.segment` (they also compile the forward-kinematics kernels and
#: the GJK of :mod:`acdm.collision.gjk` they call).
GROUP = Group("collision", ("acdm.collision.kernel", "acdm.collision.segment"), 22.0)
