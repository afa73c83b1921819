"""The collision kernels as one group compiled together
(:mod:`acdm.kinematics.kernels.warm`); importing this module compiles nothing.

>>> GROUP.modules
('acdm.collision.kernel',)
"""

from __future__ import annotations

from acdm.kinematics.kernels.warm import Group

__all__ = ["GROUP"]

#: The compiled broad phase of :mod:`acdm.collision.kernel` (it also compiles the
#: forward-kinematics kernels it calls).
GROUP = Group("collision", ("acdm.collision.kernel",), 20.0)
