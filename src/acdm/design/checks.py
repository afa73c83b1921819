"""The checks of a task that need a candidate's robot: collisions and ``changes``.

:func:`task_checks` gives the hooks :mod:`acdm.design.fast` calls (nothing when the
task asks for none of them). The robot is built once per candidate, only for the
candidates that reached that check.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.design.enumerate import Candidate
from acdm.design.fast import Checks
from acdm.design.numeric import NumericChain

__all__ = ["task_checks"]

Array = NDArray[np.float64]


class _Robots:
    """Robots of the candidates of one batch, built on first use."""

    def __init__(self, problem: Any) -> None:
        self.problem = problem
        self.built: dict[str, Any] = {}

    def __call__(self, candidate: Candidate) -> Any:
        from acdm.design.evaluate import build_robot

        robot = self.built.get(candidate.key)
        if robot is None:
            if len(self.built) > 256:
                self.built.clear()
            robot = self.built[candidate.key] = build_robot(self.problem.inventory, candidate)
        return robot


def task_checks(problem: Any) -> Checks:
    """The hooks of ``problem``'s task (see the module docstring)."""
    task = problem.task
    robots = _Robots(problem)
    checks = Checks()
    if task.current is not None:
        def feasible(candidate: Candidate, chain: NumericChain, Q: Array
                     ) -> tuple[str, str, dict[str, Any]]:
            from acdm.reconfig.api import reconfiguration

            cost = reconfiguration(task.current, robots(candidate).description).cost
            return "", "", {"changes": cost}

        checks.feasible = feasible
    return checks
