"""Kinematics core: transforms over one numeric/symbolic backend, chain steps, serial FK
and modified D-H tables (derived from any serial chain).

Importing this package does not import sympy; the symbolic backend loads it on first use.
"""

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.kinematics.backend import NUMPY, SYMPY, Backend, ExactLike, Scalar
    from acdm.kinematics.chain import (
        Chain,
        check_joint_values,
        fk,
        fk_all,
        step_matrices,
        symbolic_fk,
    )
    from acdm.kinematics.dh import MDHRow, MDHTable, derive_mdh
    from acdm.kinematics.steps import (
        MDH,
        Fixed,
        FixedMatrix,
        JointKind,
        Prismatic,
        Revolute,
        Step,
        joint_kind,
        step_matrix,
    )
    from acdm.kinematics.transforms import (
        inv_transform,
        is_rotation,
        mdh,
        pose,
        rot_axis,
        rotx,
        roty,
        rotz,
        rpy,
        trans,
    )
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.kinematics.backend": ["Backend", "ExactLike", "NUMPY", "SYMPY", "Scalar"],
        "acdm.kinematics.chain": ["Chain", "check_joint_values", "fk", "fk_all", "step_matrices",
                                  "symbolic_fk"],
        "acdm.kinematics.dh": ["MDHRow", "MDHTable", "derive_mdh"],
        "acdm.kinematics.steps": ["Fixed", "FixedMatrix", "JointKind", "MDH", "Prismatic",
                                  "Revolute", "Step", "joint_kind", "step_matrix"],
        "acdm.kinematics.transforms": ["inv_transform", "is_rotation", "mdh", "pose", "rot_axis",
                                       "rotx", "roty", "rotz", "rpy", "trans"],
    })

__all__ = [
    "MDH",
    "NUMPY",
    "SYMPY",
    "Backend",
    "Chain",
    "ExactLike",
    "Fixed",
    "FixedMatrix",
    "JointKind",
    "MDHRow",
    "MDHTable",
    "Prismatic",
    "Revolute",
    "Scalar",
    "Step",
    "check_joint_values",
    "derive_mdh",
    "fk",
    "fk_all",
    "inv_transform",
    "is_rotation",
    "joint_kind",
    "mdh",
    "pose",
    "rot_axis",
    "rotx",
    "roty",
    "rotz",
    "rpy",
    "step_matrices",
    "step_matrix",
    "symbolic_fk",
    "trans",
]
