"""Drive torques: what the motors and gears must give, beyond the link-side torques.

The model is Timor's (timor-python 1.1.1, ``Robot.id`` with ``motor_inertia=True,
friction=True``; CoBRA module databases give ``gearRatio``, ``motorInertia``,
``frictionCoulomb`` and ``frictionViscous`` per joint), per joint ``j``:

``τ_drive = τ_link + r_j² · I_j · q̈_j + d_j · q̇_j + c_j · sin(atan(100 · q̇_j))``

with ``r`` the gear ratio, ``I`` the rotor inertia (kg·m²), ``d`` the viscous and ``c``
the Coulomb friction (``sin(atan(100 q̇))`` is Timor's smooth sign). The rotors'
gyroscopic torques are left out, as in Timor.

>>> import numpy as np
>>> drive_torques(np.array([[1.0]]), np.array([[0.0]]), np.array([[2.0]]),
...               gear_ratio=[10.0], motor_inertia=[0.01]).tolist()
[[3.0]]
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.errors import ModelError

__all__ = ["drive_torques"]

F64 = NDArray[np.float64]


def drive_torques(tau_link: ArrayLike, dq: ArrayLike, ddq: ArrayLike, *,
                  gear_ratio: ArrayLike = 1.0, motor_inertia: ArrayLike = 0.0,
                  coulomb: ArrayLike = 0.0, viscous: ArrayLike = 0.0) -> F64:
    """Drive torques ``(N, dof)`` (N·m; N for prismatic joints) of link-side torques.

    Args:
        tau_link: ``(N, dof)`` link-side torques (:func:`acdm.dynamics.rne`).
        dq: ``(N, dof)`` joint speeds; ``ddq``: accelerations.
        gear_ratio: Per joint (or one for all), input over output speed.
        motor_inertia: Rotor inertia per joint, kg·m².
        coulomb: Coulomb friction per joint, N·m; ``viscous``: N·m·s/rad.
    """
    tau, v, a = (np.asarray(x, dtype=np.float64) for x in (tau_link, dq, ddq))
    if not (tau.shape == v.shape == a.shape):
        raise ModelError(f"tau_link, dq and ddq must have one shape, got {tau.shape}, "
                         f"{v.shape} and {a.shape}")
    dof = tau.shape[-1]
    r, inertia, c, d = (np.broadcast_to(np.asarray(x, dtype=np.float64), (dof,))
                        for x in (gear_ratio, motor_inertia, coulomb, viscous))
    out: F64 = tau + a * r**2 * inertia + d * v + c * np.sin(np.arctan(100.0 * v))
    return out
