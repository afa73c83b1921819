"""A robot as data: its expression, the module bound to every instance, units, base
and tool. No kinematics here — :mod:`acdm.kinematics` builds the model from this.

Semantics of a binding (documented in docs/robot-files.md):

- ``type`` names a module type of the catalog; it gives the module's geometry
  (surfaces, joint axis), mass and ratings.
- ``dh`` gives explicit modified (Craig) D-H parameters ``alpha_{i-1}, a_{i-1}, d_i,
  theta_i``; they replace the type's geometry for kinematics (the type, if given,
  still provides mass and ratings). ``theta`` is the joint offset of an R instance,
  ``d`` the offset of a D instance's variable.
- ``kind`` is needed only for an ``N`` instance bound with ``dh`` and no type.
- ``range`` gives a joint's range (overriding the type's; the only one a
  kinematics-only joint has), ``cone`` the cone limit of the universal or spherical
  joint (``×`` group) a rotary joint starts.

Closed chains (``B · (C1 + … + Ck) · P``, see :mod:`acdm.parallel`) add
:class:`BranchAnchors` (where each leg attaches on the base and on the platform),
the actuated joints and an optional nominal platform pose.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.description.bind import describe
    from acdm.description.names import NamedFrame, PartNames
    from acdm.description.types import (
        ANGLE_UNITS,
        LENGTH_UNITS,
        Binding,
        BranchAnchors,
        ConeLimit,
        DHParams,
        Instance,
        RobotDescription,
        Units,
    )
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.description.bind": ["describe"],
        "acdm.description.names": ["NamedFrame", "PartNames"],
        "acdm.description.types": ["ANGLE_UNITS", "Binding", "BranchAnchors", "ConeLimit",
                                   "DHParams", "Instance", "LENGTH_UNITS", "RobotDescription",
                                   "Units"],
    })

__all__ = ["ANGLE_UNITS", "LENGTH_UNITS", "Binding", "BranchAnchors", "ConeLimit", "DHParams",
           "Instance", "NamedFrame", "PartNames", "RobotDescription", "Units", "describe"]
