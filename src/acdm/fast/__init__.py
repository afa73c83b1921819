"""The backend switch: which kernels compute kinematics (numba or numpy).

Kept for compatibility: the switch itself is :mod:`acdm.kinematics.kernels.backend`
(``from acdm.fast import backend`` and ``from acdm.kinematics.kernels import backend``
name the same module). The compiled chain is :mod:`acdm.kinematics.compiled`, the
kinematics kernels live in :mod:`acdm.kinematics.kernels`, the compiled inverse
kinematics in :mod:`acdm.ik`.
"""

from __future__ import annotations

from acdm.kinematics.kernels import backend

__all__ = ["backend"]
