"""Numerical inverse kinematics (Robotics Toolbox layout).

- :mod:`acdm.ik.solver`: the base class :class:`IKSolver`, whose batch loop with random
  restarts calls :meth:`IKSolver.step`;
- :mod:`acdm.ik.lm`: the methods, :class:`LevenbergMarquardt` and
  :class:`DampedLeastSquares`;
- :mod:`acdm.ik.result`: :class:`IKResult` and :class:`IKBatchResult`;
- :mod:`acdm.ik.api`: :func:`ikine` and :func:`ikine_batch` (behind ``Robot.ikine``).
"""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.ik.api import ikine, ikine_batch
    from acdm.ik.lm import DampedLeastSquares, LevenbergMarquardt
    from acdm.ik.result import IKBatchResult, IKResult
    from acdm.ik.solver import IKProblem, IKSolver
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.ik.api": ["ikine", "ikine_batch"],
        "acdm.ik.lm": ["DampedLeastSquares", "LevenbergMarquardt"],
        "acdm.ik.result": ["IKBatchResult", "IKResult"],
        "acdm.ik.solver": ["IKProblem", "IKSolver"],
    })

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
