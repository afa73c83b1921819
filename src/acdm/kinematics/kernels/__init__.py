"""The kinematics kernels over a compiled chain's packed parameters
(:mod:`acdm.kinematics.kernels.layout`):

- :mod:`~acdm.kinematics.kernels.fk_kernel`, :mod:`~acdm.kinematics.kernels.jacobian_kernel`:
  numba kernels (compiled once, cached on disk), one pose or a batch;
- :mod:`~acdm.kinematics.kernels.numpy_kernels`: the same in numpy, when numba is not
  installed (and the reference the numba ones are tested against);
- :mod:`~acdm.kinematics.kernels.backend`: which of the two runs (``ACDM_KERNELS``,
  :func:`~acdm.kinematics.kernels.backend.select`);
- :mod:`~acdm.kinematics.kernels.threads`: large batches on every core;
- :mod:`~acdm.kinematics.kernels.warm`: compiling the kernels once, in background
  processes, and knowing whether they are compiled.

Importing this package imports neither numba nor the kernels.
"""
