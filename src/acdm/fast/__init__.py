"""Fast kinematics: compiled kernels over a model's parameter arrays.

- :mod:`acdm.fast.arrays`: a model's branches as constant transforms between z-axis
  joints (built once per model, the same array shapes for every configuration);
- :mod:`acdm.fast.fk_kernel`, :mod:`acdm.fast.jacobian_kernel`: numba kernels (compiled
  once, cached on disk), serial and multi-core;
- :mod:`acdm.fast.numpy_kernels`: the same in numpy, when numba is not installed;
- :mod:`acdm.fast.backend`: which of the two runs (``ACDM_KERNELS``, :func:`select`);
- :mod:`acdm.fast.api`: ``fkine`` and ``jacob0`` of a model, behind
  :meth:`acdm.robot.Robot.fkine` and :meth:`acdm.robot.Robot.jacob0`.

Importing this package imports neither numba nor the kernels.
"""
