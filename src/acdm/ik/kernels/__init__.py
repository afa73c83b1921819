"""The compiled inverse-kinematics kernels (numba; imported only when used):

- :mod:`~acdm.ik.kernels.lm_kernel`: the solvers of :mod:`acdm.ik.lm` on a batch of
  targets, with restarts;
- :mod:`~acdm.ik.kernels.pose_kernel`: one target in one call (behind ``Robot.ikine``);
- :mod:`~acdm.ik.kernels.linalg_kernel`: the normal equations and small LU solves;
- :mod:`~acdm.ik.kernels.ranges_kernel`: joint ranges as geometry
  (:mod:`acdm.ik.ranges`), start points;
- :mod:`~acdm.ik.kernels.rng_kernel`: numpy's PCG64 draws of the start offsets, bit for
  bit;
- :mod:`~acdm.ik.kernels.closed_kernel` (with :mod:`~acdm.ik.kernels.family_kernel` and
  :mod:`~acdm.ik.kernels.subproblem_kernel`): every closed-form solution of a target
  (:mod:`acdm.ik.closed.compiled`), a group of its own (:data:`CLOSED_GROUP`), with
  IK-Geo's 1D and 2D searches (:mod:`~acdm.ik.kernels.search_1d_kernel`,
  :mod:`~acdm.ik.kernels.search_errors`, :mod:`~acdm.ik.kernels.search_2d_kernel`;
  :mod:`acdm.ik.closed.search_compiled`).

They run on a compiled chain's packed parameters (:mod:`acdm.kinematics.kernels.layout`)
and reuse the kinematics kernels of :mod:`acdm.kinematics.kernels`. :data:`GROUP` and
:data:`CLOSED_GROUP` name the modules whose import compiles them
(:mod:`acdm.kinematics.kernels.warm`); importing this package imports neither numba nor
the kernels.
"""

from acdm.kinematics.kernels.warm import Group

__all__ = ["CLOSED_GROUP", "GROUP"]

#: The IK kernels, compiled together (:mod:`acdm.kinematics.kernels.warm`).
GROUP = Group("ik", ("acdm.ik.kernels.lm_kernel", "acdm.ik.kernels.pose_kernel"), 10.0)

#: The closed-form IK kernels (:mod:`acdm.ik.closed.compiled`), compiled in a process of
#: their own by the warm-up.
CLOSED_GROUP = Group("ik-closed", ("acdm.ik.kernels.closed_kernel",
                                   "acdm.ik.kernels.search_1d_kernel",
                                   "acdm.ik.kernels.search_2d_kernel"), 30.0)
