"""CoBRA cost functions (Timor 1.1.1's ``CostFunctions``): a descriptor such as
``"cyc"``, ``"mechEnergy_0.5"`` or ``"cyc,qDist_2"`` is a weighted sum of named costs
(weight 1 when none is given; ``""`` costs 0). Every cost is computed whether or not the
solution is valid.

=================  ==========================================================  =======
name               value                                                       unit
=================  ==========================================================  =======
``cyc``            the trajectory's last time                                  s
``mechEnergy``     ``Σ_k |τ_k · dq_k| (t_{k+1} − t_k)`` with the motor torques  J
``linkMechEnergy`` the same with the link torques (no rotor inertia, friction)  J
``qDist``          ``Σ_k Σ_j |q_{k+1,j} − q_{k,j}|``                              rad
``effort``         ``Σ |τ| · (t_1 − t_0)`` with the motor torques               N·m·s
``mass``           the robot's mass                                            kg
``numJ``           the number of joints                                        —
``fulfillN``       the number of goals achieved                                —
``fulfillP``       the share of goals achieved                                 —
=================  ==========================================================  =======
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from acdm.errors import TaskFileError
from acdm.tasks.motion import Motion

__all__ = ["COSTS", "cost", "parse_cost_function"]


def _energy(tau: np.ndarray, motion: Motion) -> float:
    power = np.abs(np.einsum("ij,ij->i", tau, motion.dq))[:-1]
    return float(np.sum(power * np.diff(motion.t)))


def _mass(motion: Motion) -> float:
    return float(sum(b.mass.mass_kg for inst in motion.robot.description.instances
                     if inst.module_type is not None for b in inst.module_type.bodies
                     if b.mass is not None))


#: Each cost by its CoBRA name: ``(motion, goals achieved, goals) → value``.
COSTS: dict[str, Callable[[Motion, int, int], float]] = {
    "cyc": lambda mo, _a, _n: float(mo.t[-1]),
    "mechEnergy": lambda mo, _a, _n: _energy(mo.torques, mo),
    "linkMechEnergy": lambda mo, _a, _n: _energy(mo.link_torques(), mo),
    "qDist": lambda mo, _a, _n: float(np.sum(np.abs(np.diff(mo.q, axis=0)))),
    "effort": lambda mo, _a, _n: float(np.sum(np.abs(mo.torques)) * (mo.t[1] - mo.t[0])),
    "mass": lambda mo, _a, _n: _mass(mo),
    "numJ": lambda mo, _a, _n: float(mo.robot.dof),
    "fulfillN": lambda _mo, a, _n: float(a),
    "fulfillP": lambda _mo, a, n: a / n,
}


def parse_cost_function(descriptor: str) -> tuple[tuple[str, float], ...]:
    """``(name, weight)`` of every term of ``descriptor``.

    >>> parse_cost_function("cyc,qDist_0.5")
    (('cyc', 1.0), ('qDist', 0.5))

    Raises:
        TaskFileError: An unknown name or a weight that is not a number (key path
            ``costFunction``).
    """
    if not descriptor:
        return ()
    out = []
    for term in descriptor.split(","):
        name, _, weight = term.partition("_")
        if name not in COSTS:
            raise TaskFileError(f"unknown cost {name!r}; valid: {', '.join(COSTS)}",
                                key_path=("costFunction",))
        try:
            w = float(weight.split("_")[0]) if weight else 1.0
        except ValueError:
            raise TaskFileError(f"cost {term!r}: the weight after '_' must be a number",
                                key_path=("costFunction",)) from None
        out.append((name, w))
    return tuple(out)


def cost(descriptor: str, motion: Motion, achieved: int, goals: int) -> float:
    """The value of ``descriptor`` for ``motion`` with ``achieved`` of ``goals`` goals
    achieved."""
    return float(sum(w * COSTS[name](motion, achieved, goals)
                     for name, w in parse_cost_function(descriptor)))
