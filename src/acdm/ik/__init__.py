"""Numerical inverse kinematics (Robotics Toolbox layout).

- :mod:`acdm.ik.solver`: the base class :class:`IKSolver`, whose batch loop with random
  restarts calls :meth:`IKSolver.step`;
- :mod:`acdm.ik.lm`: the methods, :class:`LevenbergMarquardt` and
  :class:`DampedLeastSquares`;
- :mod:`acdm.ik.result`: :class:`IKResult` and :class:`IKBatchResult`;
- :mod:`acdm.ik.api`: :func:`ikine` and :func:`ikine_batch` (behind ``Robot.ikine``).
"""

from acdm.ik.api import ikine, ikine_batch
from acdm.ik.lm import DampedLeastSquares, LevenbergMarquardt
from acdm.ik.result import IKBatchResult, IKResult
from acdm.ik.solver import IKProblem, IKSolver

__all__ = [
    "DampedLeastSquares",
    "IKBatchResult",
    "IKProblem",
    "IKResult",
    "IKSolver",
    "LevenbergMarquardt",
    "ikine",
    "ikine_batch",
]
