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

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from acdm.description import RobotDescription
from acdm.errors import ModelError

__all__ = ["Drives", "drive_torques", "drives_of"]

F64 = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class Drives:
    """The drive data of every joint, in joint order (defaults where the module type
    gives none: gear ratio 1, no rotor inertia, no friction, acceleration ``inf``).

    Attributes:
        gear_ratio: ``(dof,)`` input over output speed.
        motor_inertia: ``(dof,)`` rotor inertia, kg·m².
        coulomb: ``(dof,)`` Coulomb friction, N·m (N); ``viscous``: N·m·s/rad (N·s/unit).
        max_acceleration: ``(dof,)`` rad/s² (robot length unit/s²), ``inf`` if unknown.
    """

    gear_ratio: F64
    motor_inertia: F64
    coulomb: F64
    viscous: F64
    max_acceleration: F64

    def torques(self, tau_link: ArrayLike, dq: ArrayLike, ddq: ArrayLike) -> F64:
        """:func:`drive_torques` with these drives."""
        return drive_torques(tau_link, dq, ddq, gear_ratio=self.gear_ratio,
                             motor_inertia=self.motor_inertia, coulomb=self.coulomb,
                             viscous=self.viscous)


def drives_of(description: RobotDescription) -> Drives:
    """The drives of a robot's joints from its module types (CoBRA databases give them;
    the built-in catalog does not), lengths in the robot's unit."""
    rows: list[tuple[float, float, float, float, float]] = []
    unit = description.units.length
    for inst in description.instances:
        if not inst.is_joint:
            continue
        mt = inst.module_type
        if mt is None or not mt.joints:
            rows.append((1.0, 0.0, 0.0, 0.0, math.inf))
            continue
        for j in mt.in_length_unit(unit).joints:
            rows.append((j.gear_ratio or 1.0, j.motor_inertia_kgm2 or 0.0,
                         j.friction_coulomb or 0.0, j.friction_viscous or 0.0,
                         math.inf if j.max_acceleration is None else j.max_acceleration))
    table = np.array(rows, dtype=np.float64).reshape(-1, 5)
    return Drives(*(table[:, k].copy() for k in range(5)))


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
