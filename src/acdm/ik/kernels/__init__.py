"""The compiled inverse-kinematics kernels (numba; imported only when used):

- :mod:`~acdm.ik.kernels.lm_kernel`: the solvers of :mod:`acdm.ik.lm` on a batch of
  targets, with restarts;
- :mod:`~acdm.ik.kernels.pose_kernel`: one target in one call (behind ``Robot.ikine``);
- :mod:`~acdm.ik.kernels.rng_kernel`: numpy's PCG64 restart draws, bit for bit.

They run on a compiled chain's packed parameters (:mod:`acdm.kinematics.kernels.layout`)
and reuse the kinematics kernels of :mod:`acdm.kinematics.kernels`.
"""
