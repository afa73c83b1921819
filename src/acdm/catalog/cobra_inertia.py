"""Whether a CoBRA body's inertia is a rigid body's (:mod:`acdm.catalog.cobra`).

Errors for what no reading can use (a non-symmetric matrix, an inertia on a massless
body); a physically inconsistent one (not positive definite, or principal moments
breaking the triangle inequality, as IMPROV's ``L5``) is described for a warning: the
data is the vendor's and is used as given.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from acdm.catalog.cobra_schema import BodySpec
from acdm.errors import CatalogError

__all__ = ["check_inertia", "inertia_problem"]

Array = NDArray[np.float64]
KeyPath = tuple[str | int, ...]
#: Makes a located error: ``fail(message, key_path)``.
Fail = Callable[[str, KeyPath], CatalogError]


def check_inertia(body: BodySpec, fail: Fail, at: KeyPath) -> Array:
    """The body's inertia (kg·m², body frame); errors for what no reading can use (not
    symmetric, or an inertia on a massless body)."""
    inertia = np.array(body.inertia, dtype=np.float64)
    scale = max(1.0, float(np.abs(inertia).max()))
    if not np.allclose(inertia, inertia.T, atol=1e-12 * scale, rtol=0.0):
        raise fail("the inertia matrix is not symmetric", (*at, "inertia"))
    if body.mass == 0 and np.any(inertia != 0):
        raise fail("a massless body (mass 0) cannot have an inertia", (*at, "inertia"))
    return inertia


def inertia_problem(body: BodySpec, inertia: Array) -> str:
    """What is not physical about a body's inertia (``""``: nothing): it must be
    positive definite with principal moments obeying the triangle inequality
    (I3 <= I1 + I2, to within 1e-9 relative). A diagonal inertia is shown by its
    axes (``Izz 0.000743 > Ixx + Iyy = 0.000656``), another by its principal moments."""
    if body.mass == 0:
        return ""
    diagonal = not np.any(inertia - np.diag(np.diag(inertia)))
    if diagonal:
        named = sorted(zip(np.diag(inertia), ("Ixx", "Iyy", "Izz"), strict=True))
        moments = np.array([v for v, _ in named])
        names = [n for _, n in named]
    else:
        moments = np.linalg.eigvalsh((inertia + inertia.T) / 2)
        names = ["I1", "I2", "I3"]
    tol = 1e-9 * max(float(np.abs(moments).max()), 1e-300)
    shown = ", ".join(f"{n} {v:.6g}" for n, v in zip(names, moments, strict=True))
    kind = "" if diagonal else "principal moments "
    if moments[0] <= 0:
        return (f"the inertia is not positive definite ({kind}{shown} kg·m²; each must be "
                "positive)")
    if moments[0] + moments[1] < moments[2] - tol:
        return (f"the inertia is no rigid body's, it breaks the triangle inequality: "
                f"{kind}{names[2]} {moments[2]:.6g} > {names[0]} + {names[1]} = {moments[0]:.6g} "
                f"+ {moments[1]:.6g} = {moments[0] + moments[1]:.6g} kg·m²")
    return ""
