"""Modified (Craig) D-H tables, and their derivation from any serial chain.

A table's FK is ``base · A_1(q_1) · … · A_n(q_n) · tool`` with
``A_i = RotX(alpha_{i-1}) · TransX(a_{i-1}) · RotZ(theta_i) · TransZ(d_i)`` (the paper's
Equation 2); for an R row ``q_i`` adds to ``theta_i``, for a D row to ``d_i``.
``base`` is the pose of frame 0 in the chain's base frame, ``tool`` the pose of the
chain's end frame in frame n.

>>> from acdm.kinematics.steps import Fixed, Revolute
>>> from acdm.kinematics.chain import Chain
>>> table = derive_mdh(Chain((Revolute(), Fixed(xyz=(0, 0, 100)), Revolute((0, 1, 0)))))
>>> [(r.alpha, r.a, r.theta, r.d) for r in table.rows]
[(0.0, 0.0, 0.0, 100.0), (-1.5707963267948966, 0.0, 0.0, 0.0)]
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError
from acdm.kinematics.chain import Chain, fk
from acdm.kinematics.dh_frames import joint_axes, joint_frames, nearest_parallel
from acdm.kinematics.dh_table import MDHRow, MDHTable
from acdm.kinematics.steps import JointKind
from acdm.kinematics.transforms import inv_transform

__all__ = ["PARALLEL_TOL", "SNAP_TOL", "MDHRow", "MDHTable", "derive_mdh"]

SNAP_TOL = 1e-12
"""Angles within this of 0, ±π/2, ±π and lengths within ``SNAP_TOL·max(1, |v|)`` of an
integer are snapped to it (also the entries of ``base`` and ``tool``), unless that makes
the table's FK error (sampled) more than 4 times larger and above ``1e-13·scale``; then
1e-15 is tried, then no snapping."""
PARALLEL_TOL = 1e-12
"""Consecutive axes with ``|z_i × z_{i+1}| < PARALLEL_TOL`` are parallel."""
LINE_TOL = 1e-12
"""Lines closer than ``LINE_TOL·scale`` intersect (scale: the chain's size, at least 1)."""
FRAME_TOL = 1e-9
"""A step's own frame is reused as a joint frame if its z is the axis and its origin on
the axis line within this (times scale for the origin)."""
MAX_REACH = 1e3
"""A table whose lengths exceed ``MAX_REACH·scale`` (common normals far away, from nearly
parallel axes) is rejected: its FK would lose accuracy to rounding."""
CHECK_TOL = 1e-12
"""After deriving, FK of the table must match the chain's within ``min(1e-9, CHECK_TOL·scale)``
(length unit) and ``10·CHECK_TOL`` (rotation entries), else :class:`ModelError`."""


def _snap_angle(v: float, tol: float) -> float:
    for target in (0.0, math.pi / 2, -math.pi / 2, math.pi, -math.pi):
        if abs(v - target) <= tol:
            return abs(target) if abs(target) == math.pi else target + 0.0
    return v + 0.0  # no -0.0


def _snap_length(v: float, tol: float) -> float:
    r = float(round(v))
    return r + 0.0 if abs(v - r) <= tol * max(1.0, abs(v)) else v + 0.0


def _snap_matrix(M: NDArray[np.float64], tol: float) -> NDArray[np.float64]:
    out = M.copy()
    for i in range(3):
        for j in range(3):
            for target in (0.0, 1.0, -1.0):
                if abs(out[i, j] - target) <= tol:
                    out[i, j] = target
            out[i, j] += 0.0
        out[i, 3] = _snap_length(float(out[i, 3]), tol)
    return out


def _params(M: NDArray[np.float64]) -> tuple[float, float, float, float]:
    alpha = math.atan2(-M[1, 2], M[2, 2])
    theta = math.atan2(-M[0, 1], M[0, 0])
    d = M[2, 3] * math.cos(alpha) - M[1, 3] * math.sin(alpha)
    return alpha, float(M[0, 3]), theta, float(d)


def derive_mdh(chain: Chain, length_unit: str = "mm") -> MDHTable:
    """Derive the modified (Craig) D-H table of any serial chain from its axes at q = 0.

    Frame i (1 ≤ i ≤ n) has z along joint i's axis (sign kept, so ``q`` keeps its sign)
    and x along the common normal to axis i+1, from axis i to axis i+1, with origin at
    the normal's foot on axis i. The frame right after joint i's step is kept as frame
    i whenever it already is such a frame (so an MDH chain gives its own table back).
    Where the rule leaves a choice (intersecting axes: the sign of x; parallel axes: the
    origin along the axis; coincident axes and the last frame: everything), that step
    frame decides if its z is the axis and its origin on it; otherwise
    ``theta_i = 0`` (x_i = x_{i-1}) and ``d_i = 0`` (origin where x_{i-1} meets axis i),
    as Craig does. The line of a prismatic joint is the one its step gives (through
    the step's origin). Frame 0: the chain's base frame if its z is along axis 1 with
    origin on it, else the frame just before joint 1 if that is, else frame 1 at q = 0
    (always ``alpha_0 = a_0 = 0``). ``base`` and ``tool`` take the rest.

    Tolerances: axes are parallel if ``|z_i × z_{i+1}| <`` :data:`PARALLEL_TOL`; lines
    meet if closer than ``LINE_TOL·scale`` (scale: largest coordinate of the chain's
    axis points and frames at q = 0, at least 1); values are snapped (:data:`SNAP_TOL`);
    the result is checked against the chain's FK (:data:`CHECK_TOL`).

    Args:
        chain: Any chain of :mod:`~acdm.kinematics.steps`.
        length_unit: Unit of the chain's lengths, recorded in the table.

    Raises:
        ModelError: Two consecutive axes are so close to parallel (but not parallel)
            that the table would need lengths beyond ``MAX_REACH·scale`` or would not
            reproduce the chain's FK to the checked accuracy; the message names them.
    """
    frames, end, scale = joint_frames(chain, parallel_tol=PARALLEL_TOL,
                                      line_tol=LINE_TOL, frame_tol=FRAME_TOL)
    params: list[tuple[float, float, float, float]] = []
    for i in range(1, len(frames)):
        if frames[i - 1] is frames[i]:  # frame 0 chosen to coincide with frame 1
            params.append((0.0, 0.0, 0.0, 0.0))
            continue
        alpha, a, theta, d = _params(inv_transform(frames[i - 1]) @ frames[i])
        params.append((0.0, 0.0, theta, d) if i == 1 else (alpha, a, theta, d))  # frame 0 ∥ 1
    raw = _table(params, frames[0], inv_transform(frames[-1]) @ end, chain.kinds,
                 length_unit, 0.0)
    reach = max([float(np.abs(raw.base[:3, 3]).max()), float(np.abs(raw.tool[:3, 3]).max()),
                 *(max(abs(r.a), abs(r.d)) for r in raw.rows)])
    if reach > MAX_REACH * scale:
        raise _ill_conditioned(chain, f"it would need lengths of {reach:.3g} {length_unit}")
    q = _check_q(chain, scale)
    expected = fk(chain, q)
    pos0, rot0 = _fk_error(raw, q, expected)
    if pos0 > min(1e-9, CHECK_TOL * scale) or rot0 > 10 * CHECK_TOL:
        raise _ill_conditioned(chain, f"its FK would be off by {max(pos0, rot0):.3g}")
    for tol in (SNAP_TOL, 1e-15):  # snapping is cosmetic: only if it costs no accuracy
        table = _table(params, raw.base, raw.tool, chain.kinds, length_unit, tol)
        pos, rot = _fk_error(table, q, expected)
        if pos <= max(4 * pos0, 1e-13 * scale) and rot <= max(4 * rot0, 1e-13):
            return table
    return raw


def _ill_conditioned(chain: Chain, detail: str) -> ModelError:
    where = nearest_parallel(joint_axes(chain)[0])
    hint = (f"joint axes {where[0]} and {where[0] + 1} are nearly but not exactly parallel "
            f"(angle {where[1]:.3g} rad); make them exactly parallel or give them a clear "
            "angle" if where is not None else "the chain is numerically ill-conditioned")
    return ModelError(f"no accurate D-H table for this chain ({detail}): {hint}")


def _table(
    params: list[tuple[float, float, float, float]], base: NDArray[np.float64],
    tool: NDArray[np.float64], kinds: tuple[JointKind, ...], unit: str, tol: float,
) -> MDHTable:
    rows = [MDHRow(_snap_angle(al, tol), _snap_length(a, tol), _snap_angle(th, tol),
                   _snap_length(d, tol), kinds[i]) for i, (al, a, th, d) in enumerate(params)]
    return MDHTable(tuple(rows), _snap_matrix(base, tol), _snap_matrix(tool, tol), unit)


def _check_q(chain: Chain, scale: float) -> NDArray[np.float64]:
    """q = 0 and 4 fixed pseudo-random joint vectors (rad; D joints within ±scale)."""
    rng = np.random.default_rng(20240613)
    q = rng.uniform(-math.pi, math.pi, (4, chain.dof))
    for j, kind in enumerate(chain.kinds):
        if kind == "D":
            q[:, j] *= scale / math.pi
    return np.vstack([np.zeros(chain.dof), q])


def _fk_error(table: MDHTable, q: NDArray[np.float64],
              expected: NDArray[np.float64]) -> tuple[float, float]:
    """Largest FK difference to ``expected`` at ``q``: (position, rotation entries)."""
    err = np.abs(fk(table.to_chain(), q) - expected)
    return float(err[..., :3, 3].max()), float(err[..., :3, :3].max())
