"""Every IK solution of one target, for the page's solution picker (``POST
/api/ik/solutions``), each with a readable name.

The solutions are :meth:`acdm.robots.serial.Robot.ikine_all`'s, nearest to the current
joint values first. A rotary joint with a range over 2π makes each geometric branch
appear once per whole turn in range (8 branches of a 6R arm can be 512 rows): the
picker lists each branch once, at its whole turn nearest to the current joint values
(the first of ``ikine_all``'s rows whose angles, wrapped to ``(−π, π]``, differ).

A branch's name is read off its own joint axes in the robot's world frame (the
frame the view draws, ``+z`` up), from the chain's structure
(:meth:`~acdm.robots.serial.Robot.ik_structure`):

- **shoulder front / back** (joint 1 R and axes 1, 2 not parallel): the wrist point
  ``c`` (see below) seen from axis 1 lies on the side ``z1 × z2`` points to, or the
  other; *front* is the side the arm reaches to at its home pose (every joint at 0,
  kept in range; a home pose with ``c`` on axis 1 is read at the tool point). The
  two q1 branches of an arm with a shoulder offset are what Puma calls *lefty* /
  *righty*. Not named when ``c`` is on axis 1 (the shoulder singularity).
- **elbow up / down** (axes 2 and 3 parallel): in the plane across axis 2, the elbow
  (axis 3) lies above or below the line from the shoulder (axis 2) to ``c`` (above:
  towards world ``+z``); *straight* when it lies on that line, not named when that
  line is vertical (up and down are then the same).
- **wrist flip / no flip** (six joints, axes 4, 5 and 5, 6 not parallel): the sign of
  ``det[z4, z5, z6]``; *flip* when positive (the turn of joint 5 from axes 4 and 6
  aligned is negative about ``z5``, the Puma convention); *aligned* at the wrist
  singularity.

``c`` is the point of axis 4 nearest axis 5 (the wrist centre of a spherical wrist)
for five or more joints, else the tool point. Branches whose names coincide (a chain
the rules do not separate) get a number; a chain none of the rules fits (a prismatic
first joint, a closed chain is refused before) names each by its number alone.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.errors import ModelError, NotSupportedError
from acdm.ik.closed.screws import ScrewChain, screw_chain
from acdm.ik.closed.structure import ChainStructure
from acdm.kinematics.transforms import pose
from acdm.robots.serial import Robot
from acdm.web.config import WebConfig, any_robot_from, end_effector_of
from acdm.web.wording import IK_CHOICES, clean

__all__ = ["MAX_LISTED", "branch_names", "distinct_branches", "solutions_data",
           "solutions_job"]

Array = NDArray[np.float64]

#: At most this many branches are listed (a numeric union can give more).
MAX_LISTED = 32
#: Relative length (× the chain's length scale) below which a point is on a line.
_ON = 1e-6
#: Two rows are the same branch when their wrapped angles agree to this (rad).
_SAME = 1e-6


def _axes_at(s: ScrewChain, q: Array) -> tuple[Array, Array, Array]:
    """World axes ``(n, 3)``, a point on each ``(n, 3)`` and the tool point ``(3,)`` at
    ``q`` (the product of exponentials of :class:`ScrewChain`)."""
    axes, points, T = s.placed(q)
    return axes, points, T[:3, 3]


def _nearest_on(p: Array, h: Array, p2: Array, h2: Array) -> Array:
    """The point of line ``(p, h)`` nearest line ``(p2, h2)`` (``p`` if parallel)."""
    w = p - p2
    b = float(h @ h2)
    d, e = float(h @ w), float(h2 @ w)
    den = 1.0 - b * b
    if den < 1e-12:
        return p
    t = (b * e - d) / den
    return np.asarray(p + t * h, dtype=np.float64)


def _wrist_point(axes: Array, points: Array, tool: Array) -> Array:
    if len(axes) >= 5:
        return _nearest_on(points[3], axes[3], points[4], axes[4])
    return tool


def _shoulder_side(axes: Array, points: Array, c: Array, scale: float) -> float:
    """``(z1 × z2)·r`` with ``r`` the wrist point off axis 1; 0 on the axis."""
    z1 = axes[0]
    r = c - points[0]
    r = r - (r @ z1) * z1
    if np.linalg.norm(r) <= _ON * scale:
        return 0.0
    return float(np.cross(z1, axes[1]) @ r)


def _elbow(axes: Array, points: Array, c: Array, scale: float) -> str | None:
    z2 = axes[1]
    s = points[1]
    e = points[2] - ((points[2] - s) @ z2) * z2   # into the plane across axis 2 at s
    w = c - ((c - s) @ z2) * z2
    u = w - s
    if np.linalg.norm(u) <= _ON * scale:
        return None
    u = u / np.linalg.norm(u)
    perp = (e - s) - ((e - s) @ u) * u
    if np.linalg.norm(perp) <= _ON * scale:
        return "elbow straight"
    up = np.array([0.0, 0.0, 1.0])
    across = up - (up @ z2) * z2 - (up @ u) * u     # world up, across the line in the plane
    if np.linalg.norm(across) <= _ON:
        return None
    return "elbow up" if perp @ across > 0 else "elbow down"


def _wrist(axes: Array) -> str:
    d = float(np.linalg.det(np.stack([axes[3], axes[4], axes[5]])))
    if abs(d) <= 1e-9:
        return "wrist aligned"
    return "wrist flip" if d > 0 else "wrist no flip"


def branch_names(s: ScrewChain, structure: ChainStructure, rows: Array,
                 home: Array) -> list[str]:
    """The name of each row of ``rows`` (``(m, n)``, the chain's own joints), by the
    rules of this module; ``home``: the chain's home joint values (the *front*)."""
    n = s.dof
    parallel = set(structure.parallel)
    shoulder = n >= 3 and bool(s.revolute[0]) and (1, 2) not in parallel
    elbow = n >= 3 and (2, 3) in parallel and bool(s.revolute[1] and s.revolute[2])
    wrist = n == 6 and (4, 5) not in parallel and (5, 6) not in parallel
    front = 1.0
    if shoulder:
        axes, points, tool = _axes_at(s, home)
        side = _shoulder_side(axes, points, _wrist_point(axes, points, tool), s.length_scale)
        if side == 0.0:
            side = _shoulder_side(axes, points, tool, s.length_scale)
        front = -1.0 if side < 0 else 1.0
    names: list[str] = []
    for q in rows:
        axes, points, tool = _axes_at(s, q)
        c = _wrist_point(axes, points, tool)
        parts: list[str] = []
        if shoulder:
            side = _shoulder_side(axes, points, c, s.length_scale)
            if side != 0.0:
                parts.append("shoulder front" if side * front > 0 else "shoulder back")
        if elbow:
            name = _elbow(axes, points, c, s.length_scale)
            if name:
                parts.append(name)
        if wrist:
            parts.append(_wrist(axes))
        names.append(", ".join(parts))
    return _numbered(names)


def _numbered(names: list[str]) -> list[str]:
    """Names made distinct: a repeated (or empty) name gets its number."""
    seen: dict[str, int] = {}
    for name in names:
        seen[name] = seen.get(name, 0) + 1
    out, count = [], dict.fromkeys(seen, 0)
    for k, name in enumerate(names, start=1):
        if not name:
            out.append(f"solution {k}")
        elif seen[name] > 1:
            count[name] += 1
            out.append(f"{name} ({count[name]})")
        else:
            out.append(name)
    return out


def distinct_branches(q: Array, revolute: NDArray[np.bool_]) -> list[int]:
    """Indices of the first row of each branch: rows whose rotary angles, wrapped to
    ``(−π, π]``, and other values agree to 1e-6 are one branch at other whole turns."""
    wrapped = q.copy()
    wrapped[:, revolute] = np.angle(np.exp(1j * q[:, revolute]))
    kept: list[int] = []
    for i, row in enumerate(wrapped):
        if all(np.max(np.abs(np.angle(np.exp(1j * (row - wrapped[k]))) * revolute
                             + np.abs(row - wrapped[k]) * ~revolute)) > _SAME for k in kept):
            kept.append(i)
    return kept


def solutions_data(robot: Robot, xyz: Sequence[float], rpy: Sequence[float],
                   q0: Sequence[float] | None, end_effector: str | None,
                   orientation: str = "full") -> dict[str, Any]:
    """Every branch of the IK of a target pose (position in the length unit,
    roll-pitch-yaw in rad), nearest to ``q0`` first, each named (module docstring).

    ``orientation`` ``full`` (the pose) or ``ignore`` (the position only); ``free-yaw``
    is refused (``ikine_all`` has no such task). Each solution: ``q`` (the whole joint
    vector), ``name``, ``exact`` (False: a least-squares approximation or a numeric
    solve's answer), ``singular``, ``err_pos`` (length unit), ``err_rot`` (rad) and
    ``distance`` (``|q − q0|``, rad and length unit mixed as in ``q``).

    ``continuum`` is True (and the list empty, ``note`` saying why) for a task with
    more free joints than dimensions (a position on a 6-DOF arm); ``note`` also says
    when the solutions are numeric solves (a sample, not necessarily all).

    Raises:
        NotSupportedError: ``free-yaw``.
        ModelError: ``q0`` of the wrong length.
    """
    if orientation not in ("full", "ignore"):
        raise NotSupportedError(
            f"every solution is offered for '{IK_CHOICES['full']}' and "
            f"'{IK_CHOICES['ignore']}'; '{IK_CHOICES.get(orientation, orientation)}' has "
            "one solution at a time (Solve)")
    if q0 is not None and len(q0) != robot.dof:
        raise ModelError(f"q0 has {len(q0)} values; this robot has {robot.dof} joints")
    T = np.asarray(pose(list(xyz), list(rpy)), dtype=np.float64)
    ee = end_effector_of(robot, end_effector)
    start = np.zeros(robot.dof) if q0 is None else np.asarray(q0, dtype=np.float64)
    mask = [1.0, 1.0, 1.0, 0.0, 0.0, 0.0] if orientation == "ignore" else None
    try:
        found = robot.ikine_all(T, start, end_effector=ee, mask=mask)
    except ModelError as error:
        # a task with more free joints than dimensions (ikine_all's own check; its
        # advice names the `fixed` argument, which the page does not have)
        if "continuum" not in str(error):
            raise
        return {"solutions": [], "rows": 0, "branches": 0, "continuum": True,
                "note": (f"'{IK_CHOICES[orientation]}' leaves this robot more joints than "
                         "the task has dimensions: its solutions form a continuum, with no "
                         "list of them; Solve gives the one nearest the current pose"
                         + ("" if orientation == "full" else f", '{IK_CHOICES['full']}' "
                            "may have a list")),
                "family": None, "method": None, "task": None, "idle": [],
                "end_effector": ee or robot.end_effectors[0], "orientation": orientation,
                "target": T.tolist(), "q0": start.tolist()}
    ik = robot.ik_context
    b = ik.branch(ee)
    joints = list(b.joints)
    revolute = np.asarray(ik.revolute, dtype=bool)
    keep = distinct_branches(found.q, revolute)[:MAX_LISTED] if len(found) else []
    rows = found.q[keep]
    s = screw_chain(ik.model.chain(b.end_effector))
    home = np.clip(np.zeros(len(joints)), b.lower, b.upper)
    names = branch_names(s, robot.ik_structure(ee), rows[:, joints], home) if keep else []
    listed = [{"q": row.tolist(), "name": name, "exact": bool(found.exact[k]),
               "singular": bool(found.singular[k]),
               "err_pos": clean(float(found.err_pos[k]), b.length_scale),
               "err_rot": clean(float(found.err_rot[k])),
               "distance": float(np.linalg.norm(row - start))}
              for k, row, name in zip(keep, rows, names, strict=True)]
    note = None
    if found.method == "numeric":
        note = ("found by numeric solves from many starts (no closed form or search for "
                "this chain): a sample, not necessarily every solution")
    return {"solutions": listed, "rows": len(found), "continuum": False, "note": note,
            "branches": len(distinct_branches(found.q, revolute)) if len(found) else 0,
            "family": found.family, "method": found.method, "task": found.task,
            "idle": list(found.idle), "end_effector": ee or robot.end_effectors[0],
            "orientation": orientation, "target": T.tolist(), "q0": start.tolist()}


def solutions_job(cfg: WebConfig, robot: Mapping[str, Any], xyz: Sequence[float],
                  rpy: Sequence[float], q0: Sequence[float] | None,
                  end_effector: str | None, orientation: str = "full") -> dict[str, Any]:
    """``POST /api/ik/solutions`` (run in a worker, :mod:`acdm.web.jobs`' form).

    Raises:
        NotSupportedError: A closed chain (its assembly modes are the page's
            *Find assembly modes*).
    """
    r = any_robot_from(robot, cfg)
    if not isinstance(r, Robot):
        raise NotSupportedError("every IK solution is offered for serial robots and trees; "
                                "a closed chain's assemblies are listed by 'Find assembly "
                                "modes'")
    return solutions_data(r, xyz, rpy, q0, end_effector, orientation)
