"""The design search's compiled kernel as a group compiled with the others
(:mod:`acdm.kinematics.kernels.warm`); importing this module compiles nothing.

>>> GROUP.modules, GROUP.after
(('acdm.design.kernels',), 'ik')
"""

from __future__ import annotations

from acdm.kinematics.kernels.warm import Group

__all__ = ["GROUP"]

#: :func:`acdm.design.kernels.solve_many` (the IK of many candidates at many targets),
#: which calls the IK group's solver (:mod:`acdm.ik.kernels.lm_kernel`): compiled after
#: that group, in the same process, so that neither compiles the solver twice.
GROUP = Group("design", ("acdm.design.kernels",), 5.0, after="ik")
