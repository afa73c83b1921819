"""IK of the search families: two parallel axes, two intersecting axes (a 1D search)
and the general 6R chain (a 2D search), IK-Geo's decompositions (Elias & Wen, 2022/2024)
derived here in this module's notation.

The chain is written IK-Geo's way: ``p_0 = o1``, ``p_i = o_{i+1} − o_i``, ``R = T_R M_Rᵀ``
and ``p16 = o6_t − o1`` (axis 6's point where the target puts it, less ``o1``), so that
``p16 = R1 p1 + R1 R2 p2 + … + R1 ··· R5 p5`` with ``Ri = rot(h_i, q_i)``.

- *2 ∥ 3* (direction ``k``), search over ``q1``: joints 2, 3 keep the components along
  ``k``, so ``k · R4 p4 + (Rᵀ R1 k) · R6ᵀ p5 = k · (R1ᵀ p16 − p1 − p2 − p3)`` and
  ``(Rᵀ R1 k) · R6ᵀ h5 − k · R4 h5 = 0``: subproblem 6 in ``(−q6, q4)``; ``q2 + q3`` by
  subproblem 1; the error is ``|v| − |p2|`` for ``v = R2 p2`` as the rest requires.
- *5 ∩ 6* (at ``w``), search over ``q4``: the point ``w`` fixes ``(q1, q2, q3)`` by
  subproblem 5; the error is ``h5 · (R04ᵀ R h6) − h5 · h6`` (axis 6 must be reachable
  by joint 5).
- *general*, search over ``(q1, q2)``: ``(q3, q4, q5)`` by subproblem 5 from axis 6's
  point; the error is ``R05ᵀ R h6 − h6`` along two directions ⊥ ``h6`` (and ``R05ᵀ R h6``
  on the side of ``h6``).

A chain with its parallel pair at 4, 5 or its meeting pair at 1, 2 is solved from the
tool back; any other 6R chain by the 2D search, which serves every 6R chain.

Exact and approximate: the search returns every refined root whose error is within
:data:`ROOT_TOL` (relative), and every nearly tangent root (a small local minimum of
the error without a sign change) that Gauss–Newton on the whole chain (:func:`polish`)
takes onto the target; ``ikine_all`` then flags a solution exact when its forward
kinematics meets the target to ``EXACT_TOL`` of the reach (and rad). Without any root
(an unreachable target) the sample of least error is returned, flagged approximate.
Sample densities: :data:`SAMPLES_1D` angles (1D) and :data:`SAMPLES_2D` squared (2D).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from acdm.ik.closed.screws import ScrewChain
from acdm.ik.closed.search import TOUCH_TOL, Root, search_1d, search_2d
from acdm.ik.closed.search_compiled import (
    TWO_INTERSECTING,
    TWO_PARALLEL,
    compiled_1d,
    compiled_2d,
)
from acdm.ik.closed.subproblem5 import rotate, sp5
from acdm.ik.closed.subproblem6 import sp6
from acdm.ik.closed.wrist import Candidate, meeting_point, perpendicular, tool_point

__all__ = ["ROOT_TOL", "SAMPLES_1D", "SAMPLES_2D", "general_error", "isolated", "polish",
           "search_ik", "search_kind", "singular", "two_intersecting_error", "two_parallel_error"]

Array = NDArray[np.float64]

SAMPLES_1D = 360
"""Samples of the 1D search over ``[−π, π)`` (one per degree)."""

SAMPLES_2D = 72
"""Samples per angle of the 2D search (a 72 × 72 grid, 5°)."""

ROOT_TOL = 1e-10
"""A refined root's error is at most this (relative to the chain's length scale for
the position error of the 2 ∥ 3 search; unitless otherwise)."""

SINGULAR_TOL = 1e-7
"""A search solution is flagged singular when the Jacobian's smallest singular value
(velocity rows per length scale) is at most this."""

PARALLEL_TOL = 1e-9
MEET_TOL = 1e-9


def _angle(k: Array, a: Array, b: Array) -> float:
    """Subproblem 1: the angle about ``k`` that turns ``a`` toward ``b``."""
    ka, kb = float(k @ a), float(k @ b)
    a = a - ka * k
    b = b - kb * k
    c = a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]
    return math.atan2(k[0] * c[0] + k[1] * c[1] + k[2] * c[2], float(a @ b))


def _rot(k: Array, theta: float) -> Array:
    c, s = math.cos(theta), math.sin(theta)
    x, y, z = k[0], k[1], k[2]
    C = 1.0 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def _parallel(a: Array, b: Array) -> bool:
    return bool(np.linalg.norm(np.cross(a, b)) <= PARALLEL_TOL)


def _meet(s: ScrewChain, i: int, j: int) -> bool:
    n = np.cross(s.axes[i], s.axes[j])
    size = float(np.linalg.norm(n))
    if size <= PARALLEL_TOL:
        return False
    return abs(float((s.points[j] - s.points[i]) @ n)) / size <= MEET_TOL * s.length_scale


def search_kind(s: ScrewChain) -> tuple[str, bool]:
    """``("2 ∥ 3" | "5 ∩ 6" | "general", reversed)``: the search that serves ``s``."""
    for chain, back in ((s, False), (s.reversed(), True)):
        if _parallel(chain.axes[1], chain.axes[2]):
            return "2 ∥ 3", back
    for chain, back in ((s, False), (s.reversed(), True)):
        if _meet(chain, 4, 5):
            return "5 ∩ 6", back
    return "general", False


def _rot_chain(h: Array, first: int, q: Array) -> Array:
    """``rot(h[first], q[0]) rot(h[first + 1], q[1]) ···``."""
    out = np.eye(3)
    for i in range(q.shape[0]):
        out = out @ _rot(h[first + i], float(q[i]))
    return out


def two_parallel_error(q1: float, args: tuple[Array, ...], e: Array, part: Array) -> int:
    """The 2 ∥ 3 search's branches at ``q1``: errors into ``e``, ``(q4, q6, q2 + q3)``
    into ``part``. ``args``: ``(h, R, p16, V, K, P, c)`` with ``V`` the rows ``p1 … p5``,
    ``K, P`` subproblem 6's fixed axes and vectors, ``c = (|p2|, length scale)``."""
    h, R, p16, V, K, P, c = args
    k = h[1]
    R1 = _rot(h[0], q1)
    w = R1.T @ p16
    hv = R.T @ (R1 @ k)
    H = np.empty((4, 3))
    H[0], H[1], H[2], H[3] = hv, k, hv, k
    pairs, n, _, _ = sp6(H, K, P, float(k @ (w - V[0] - V[1] - V[2])), 0.0, False)
    for m in range(n):
        q6, q4 = -pairs[m, 0], pairs[m, 1]
        a = rotate(h[3], q4, h[4])
        b = R1.T @ (R @ rotate(h[5], -q6, h[4]))
        t23 = _angle(k, a, b)
        v = (w - V[0] - rotate(k, t23, V[2] + rotate(h[3], q4, V[3]))
             - R1.T @ (R @ rotate(h[5], -q6, V[4])))
        e[m] = (float(np.linalg.norm(v)) - c[0]) / c[1]
        part[m, 0], part[m, 1], part[m, 2] = q4, q6, t23
    return n


class _NotCompiled(Exception):
    """The compiled search did not answer (``compiled_only``: no numpy reference)."""


def _search_1d(kind: int, args: tuple[Array, ...], samples: int, compiled_only: bool
               ) -> tuple[list[Root], Root, list[Root]]:
    """The 1D search ``kind``: compiled where the compiled kernels are active
    (:mod:`acdm.ik.closed.search_compiled`), else the numpy reference (unless
    ``compiled_only``: then :class:`_NotCompiled`)."""
    found = compiled_1d(kind, args, samples)
    if found is not None:
        return found
    if compiled_only:
        raise _NotCompiled
    err = two_parallel_error if kind == TWO_PARALLEL else two_intersecting_error
    return search_1d(err, args, 3, samples)


def _two_parallel(s: ScrewChain, T: Array, samples: int, compiled_only: bool = False
                  ) -> list[tuple[Array, bool]]:
    h, o = s.axes, s.points
    k = h[1]
    R = T[:3, :3] @ s.M[:3, :3].T
    p16 = tool_point(T, s.M, o[5]) - o[0]
    V = o[1:] - o[:-1]  # p1 … p5
    K = np.array([h[5], h[3], h[5], h[3]])
    P = np.array([V[4], V[3], h[4], -h[4]])
    args = (h, R, p16, V, K, P, np.array([float(np.linalg.norm(V[1])), s.length_scale]))

    def complete(x: Array, part: Array) -> Array:
        q1, (q4, q6, t23) = float(x[0]), part
        R1, R4, R6 = _rot(h[0], q1), _rot(h[3], q4), _rot(h[5], q6)
        w = R1.T @ p16
        v = w - V[0] - rotate(k, t23, V[2] + R4 @ V[3]) - R1.T @ (R @ (R6.T @ V[4]))
        q2 = _angle(k, V[1], v)
        R5 = R4.T @ _rot(k, t23).T @ R1.T @ R @ R6.T
        u = perpendicular(h[4], h[3])
        q5 = _angle(h[4], u, R5 @ u)
        # rot(h2, q2) rot(h3, q3) = rot(k, t23) with h3 = ±k (anti-parallel: the paper's arm)
        q3 = math.remainder((t23 - q2) * float(h[2] @ k), 2 * math.pi)
        return np.array([q1, q2, q3, q4, q5, q6])

    return _finish(s, T, *_search_1d(TWO_PARALLEL, args, samples, compiled_only),
                   complete)


def two_intersecting_error(q4: float, args: tuple[Array, ...], e: Array, part: Array
                           ) -> int:
    """The 5 ∩ 6 search's branches at ``q4``: errors into ``e``, ``(q1, q2, q3)`` into
    ``part``. ``args``: ``(h, o, w, p0, p1, p2, Rh6)`` with ``w`` the meeting point of
    axes 5 and 6 and subproblem 5's fixed vectors."""
    h, o, w, p0, p1, p2, Rh6 = args
    h56 = float(h[4] @ h[5])
    p3 = (o[3] - o[2]) + rotate(h[3], q4, w - o[3])
    angles, n, _, _ = sp5(p0, p1, p2, p3, h[0], h[1], h[2], False)
    q = np.empty(4)
    for m in range(n):
        q[0], q[1], q[2], q[3] = -angles[m, 0], angles[m, 1], angles[m, 2], q4
        e[m] = float(h[4] @ (_rot_chain(h, 0, q).T @ Rh6)) - h56
        part[m] = q[:3]
    return n


def _two_intersecting(s: ScrewChain, T: Array, samples: int, compiled_only: bool = False
                      ) -> list[tuple[Array, bool]]:
    h, o = s.axes, s.points
    R = T[:3, :3] @ s.M[:3, :3].T
    w = meeting_point(h[4], o[4], h[5], o[5])
    wt = tool_point(T, s.M, w)
    args = (h, o, w, o[0] - o[1], wt - o[0], o[2] - o[1], R @ h[5])

    def complete(x: Array, part: Array) -> Array:
        q4 = float(x[0])
        Rr = _rot_chain(h, 0, np.array([part[0], part[1], part[2], q4])).T @ R  # rot5 rot6
        q5 = _angle(h[4], h[5], Rr @ h[5])
        u = perpendicular(h[5], h[4])
        q6 = _angle(h[5], u, _rot(h[4], q5).T @ Rr @ u)
        return np.array([part[0], part[1], part[2], q4, q5, q6])

    return _finish(s, T, *_search_1d(TWO_INTERSECTING, args, samples, compiled_only),
                   complete)


def general_error(q1: float, q2: float, args: tuple[Array, ...], e: Array, part: Array
                  ) -> int:
    """The 2D search's branches at ``(q1, q2)``: 2-vector errors into ``e``, ``(q3, q4,
    q5)`` into ``part``. ``args``: ``(h, p16, V, Rh6, a, b)`` with ``V`` the rows
    ``p1 … p5`` and ``a, b`` two directions ⊥ ``h6``."""
    h, p16, V, Rh6, a, b = args
    y = rotate(h[1], -q2, rotate(h[0], -q1, p16) - V[0]) - V[1]
    angles, n, _, _ = sp5(-V[2], y, V[3], V[4], h[2], h[3], h[4], False)
    count = 0
    q = np.empty(5)
    for m in range(n):
        q[0], q[1], q[2], q[3], q[4] = q1, q2, -angles[m, 0], angles[m, 1], angles[m, 2]
        u = _rot_chain(h, 0, q).T @ Rh6
        if float(u @ h[5]) <= 0.0:  # the wrong side: R05 h6 = −R h6
            continue
        e[count, 0], e[count, 1] = float(a @ u), float(b @ u)
        part[count] = q[2:]
        count += 1
    return count


def _general(s: ScrewChain, T: Array, samples: int, compiled_only: bool = False
             ) -> list[tuple[Array, bool]]:
    h, o = s.axes, s.points
    R = T[:3, :3] @ s.M[:3, :3].T
    p16 = tool_point(T, s.M, o[5]) - o[0]
    a = perpendicular(h[5], h[4])
    args = (h, p16, o[1:] - o[:-1], R @ h[5], a, np.cross(h[5], a))

    def complete(x: Array, part: Array) -> Array:
        q = np.array([x[0], x[1], part[0], part[1], part[2]])
        Rr = _rot_chain(h, 0, q).T @ R  # rot6
        return np.array([*q, _angle(h[5], a, Rr @ a)])

    found = compiled_2d(args, samples, ROOT_TOL)
    if found is None and compiled_only:
        raise _NotCompiled
    roots, best = search_2d(general_error, args, 3, samples, ROOT_TOL) if found is None \
        else found
    return _finish(s, T, roots, best, [], complete)


def _pose_and_jacobian(s: ScrewChain, q: Array) -> tuple[Array, Array]:
    """The tool pose at ``q`` and the spatial Jacobian (rows: the tool point's velocity,
    then the angular velocity)."""
    G = np.eye(4)
    axes = np.zeros((6, 3))
    points = np.zeros((6, 3))
    for i in range(6):
        axes[i] = G[:3, :3] @ s.axes[i]
        points[i] = G[:3, :3] @ s.points[i] + G[:3, 3]
        E = np.eye(4)
        E[:3, :3] = _rot(s.axes[i], float(q[i]))
        E[:3, 3] = s.points[i] - E[:3, :3] @ s.points[i]
        G = G @ E
    F = G @ s.M
    J = np.zeros((6, 6))
    J[:3] = np.cross(axes, F[:3, 3] - points).T  # one call for the six columns
    J[3:] = axes.T
    return F, J


def singular(s: ScrewChain, q: Array) -> bool:
    """The chain's Jacobian at ``q`` has rank < 6: its smallest singular value, with the
    velocity rows divided by the length scale, is at most :data:`SINGULAR_TOL`."""
    J = _pose_and_jacobian(s, q)[1]
    J[:3] /= s.length_scale
    return bool(np.linalg.svd(J, compute_uv=False)[-1] <= SINGULAR_TOL)


#: Two fixed joint vectors of no special value (rad): :func:`isolated` tests the rank there.
_GENERIC = np.array([[0.3, -0.7, 1.1, 0.4, -1.3, 0.9], [-1.2, 0.5, -0.4, 2.1, 0.8, -0.6]])


def isolated(s: ScrewChain) -> bool:
    """Whether the 6R chain ``s`` has isolated solutions: its Jacobian has full rank
    (smallest singular value above :data:`SINGULAR_TOL`, velocity rows per length
    scale) at one of two fixed generic joint vectors. Otherwise it is rank deficient
    everywhere (e.g. axes in only three directions, four of them parallel), every
    reachable pose has a continuum of solutions, and the searches have no roots to
    find (on such chains the compiled 1D search can take seconds)."""
    for q in _GENERIC:
        J = _pose_and_jacobian(s, q)[1]
        J[:3] /= s.length_scale
        if np.linalg.svd(J, compute_uv=False)[-1] > SINGULAR_TOL:
            return True
    return False


def polish(s: ScrewChain, T: Array, q: Array, iterations: int = 40) -> tuple[Array, bool]:
    """Gauss–Newton on the whole chain's pose error from ``q`` (for nearly tangent
    roots, which have no sign change to refine; the tests also polish ik_geo's
    unrefined roots with it); True when the pose meets ``T`` to 1e-13 of the length
    scale and 1e-13 rad."""
    q = q.copy()
    err = np.zeros(6)
    for _ in range(iterations):
        F, J = _pose_and_jacobian(s, q)
        err[:3] = T[:3, 3] - F[:3, 3]
        D = T[:3, :3] @ F[:3, :3].T
        w = 0.5 * np.array([D[2, 1] - D[1, 2], D[0, 2] - D[2, 0], D[1, 0] - D[0, 1]])
        sin = float(np.linalg.norm(w))
        angle = math.atan2(sin, 0.5 * (D[0, 0] + D[1, 1] + D[2, 2] - 1.0))
        err[3:] = w * (angle / sin) if sin > 0 else 0.0
        if (np.linalg.norm(err[:3]) <= 1e-13 * s.length_scale
                and np.linalg.norm(err[3:]) <= 1e-13):
            return q, True
        step = np.linalg.lstsq(J, err, rcond=None)[0]
        if not np.all(np.isfinite(step)):
            return q, False
        size = float(np.linalg.norm(step))
        q += step if size <= 0.5 else step * (0.5 / size)
    return q, False


def _finish(s: ScrewChain, T: Array, roots: list[Root], best: Root, touches: list[Root],
            complete: Callable[[Array, Array], Array]) -> list[tuple[Array, bool]]:
    """The completed roots whose error met :data:`ROOT_TOL`; the touches (nearly tangent
    roots) and the roots that stopped short of :data:`ROOT_TOL` (next to a fold)
    polished on the whole chain and kept where that meets the target; when there
    is neither, the least-error sample, polished when it can be, else flagged
    approximate."""
    out = [(complete(x, part), True) for x, part, err in roots if err <= ROOT_TOL]
    # a root refined next to a fold, where the error's slope is unbounded, can stop a
    # little above ROOT_TOL: polished like a touch
    touches = touches + [r for r in roots if ROOT_TOL < r[2] <= TOUCH_TOL]
    for x, part, _ in touches:
        q, ok = polish(s, T, complete(x, part))
        if ok:
            out.append((q, True))
    if not out and math.isfinite(best[2]):
        q0 = complete(best[0], best[1])
        q, ok = polish(s, T, q0)
        out.append((q, True) if ok else (q0, False))
    return out


def search_ik(s: ScrewChain, T: Array, free: Array, samples: int | None = None, *,
              compiled_only: bool = False) -> list[Candidate]:
    """Every solution the search finds for the tool pose ``T`` (module docstring).

    Args:
        s: A chain of six R joints.
        T: ``(4, 4)`` target tool pose, base frame.
        free: ``(6,)`` unused (a search has no free angle to take; kept for the
            dispatch's signature).
        samples: Sample density (default :data:`SAMPLES_1D` or :data:`SAMPLES_2D`).
        compiled_only: Only the compiled search (no solutions, ``[]``, where it does
            not answer: the compiled kernels not active, or more rows than its output
            holds, as on degenerate chains such as 4 ∥ 5 ∥ 6, where the numpy
            reference can take seconds): the design search's reach check.

    Returns:
        ``(q, refined, singular)`` for each root: ``refined`` is True when the root's
        error met :data:`ROOT_TOL`; ``singular`` when the Jacobian there has rank < 6
        (:func:`singular`; the search then gives finite values but not a whole
        continuum of solutions); angles in ``(−π, π]``.
    """
    kind, back = search_kind(s)
    chain = s.reversed() if back else s
    target: Array = np.asarray(np.linalg.inv(T) if back else T, dtype=np.float64)
    try:
        if kind == "2 ∥ 3":
            found = _two_parallel(chain, target, samples or SAMPLES_1D, compiled_only)
        elif kind == "5 ∩ 6":
            found = _two_intersecting(chain, target, samples or SAMPLES_1D, compiled_only)
        else:
            found = _general(chain, target, samples or SAMPLES_2D, compiled_only)
    except _NotCompiled:
        return []
    out: list[Candidate] = []
    for q, ok in found:
        q = np.array([math.atan2(math.sin(v), math.cos(v)) for v in q])
        flat = singular(chain, q)
        out.append((-q[::-1].copy() if back else q, ok, flat))
    _ = free
    return out
