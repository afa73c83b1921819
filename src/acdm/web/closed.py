"""What the web configurator computes for a closed-chain robot (the serial side is
:mod:`acdm.web.api`): the model with both mobility counts, the scene at an assembly
(by continuity from the one shown, or every assembly mode found), FK and IK.

The page's sliders are the actuated joints (``q``, ``robot.actuated`` order); the
server answers with the full joint vector of the assembly it drew (``assembly.q``),
which the page sends back as ``q_full`` with the next slider move so that the robot
stays in its assembly mode. Lengths in the robot's length unit, angles in rad.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np
from numpy.typing import NDArray

from acdm.algebra import to_latex, to_unicode
from acdm.errors import ModelError
from acdm.io.export_tree import matrix_to_rpy
from acdm.kinematics.transforms import pose
from acdm.parallel.mobility import Mobility
from acdm.parallel.results import AssemblyMode, ParallelFKResult
from acdm.robots.closed import ParallelRobot
from acdm.scene.closed import closed_scene, closed_shapes
from acdm.web.scene import geometry_data as shapes_geometry
from acdm.web.scene import meshes_of, scene_lists, shape_records
from acdm.web.wording import IK_MASKS

__all__ = [
    "fk_data",
    "geometry_data",
    "ik_data",
    "mesh_data",
    "mobility_data",
    "mobility_line",
    "mode_names",
    "model_data",
    "scene_data",
    "symbolic_data",
]

Array = NDArray[np.float64]

#: Random starts of a search for every assembly mode.
SEARCH_STARTS = 12


def _pose(T: Array) -> dict[str, Any]:
    return {"matrix": T.tolist(), "xyz": T[:3, 3].tolist(),
            "rpy": [float(v) for v in matrix_to_rpy(T[:3, :3])]}


def _vector(values: Sequence[float] | None, n: int, what: str, names: Sequence[str]
            ) -> Array | None:
    if values is None:
        return None
    if len(values) != n:
        raise ModelError(f"{what} has {len(values)} values; this robot has {n} "
                         f"({', '.join(names)})")
    return np.asarray(values, dtype=np.float64)


def mobility_data(robot: ParallelRobot) -> dict[str, Any]:
    """Both mobility counts at the reference assembly: Grübler–Kutzbach (with its
    formula) and the rank of the constraint Jacobian, and the note on them."""
    m = robot.mobility()
    g = m.grubler
    return {"mobility": m.mobility, "note": m.note, "line": mobility_line(m),
            "grubler": {"mobility": g.mobility, "formula": g.formula(), "space": g.space,
                        "loops": g.loops},
            "rank": None if m.rank is None else {"mobility": m.rank.mobility,
                                                 "rank": m.rank.rank,
                                                 "locked": m.rank.locked}}


def mobility_line(m: Mobility) -> str:
    """One sentence on the mobility that agrees with itself: the mobility shown and,
    when the Grübler–Kutzbach count differs from it, why (the rank of the constraint
    Jacobian at the assembly counts dependent loop equations once; the count cannot)."""
    g = m.grubler
    if m.rank is None:
        return f"Mobility {m.mobility} by the Grübler–Kutzbach count: {g.formula()}"
    if g.mobility == m.rank.mobility:
        return (f"Mobility {m.mobility}: the Grübler–Kutzbach count ({g.formula()}) and "
                "the rank of the constraint Jacobian agree")
    return (f"Mobility {m.rank.mobility} by the rank of the constraint Jacobian at the "
            f"assembly; the Grübler–Kutzbach count gives {g.mobility} ({g.formula()}), "
            "which misses that some loop equations are dependent (a special geometry, "
            "such as parallelograms)")


def _short(v: float) -> str:
    text = f"{v:.1f}"
    return "0.0" if text == "-0.0" else text


def mode_names(modes: Sequence[AssemblyMode], unit: str, passive: Sequence[str],
               shown: Sequence[Array]) -> list[str]:
    """A distinct name for each assembly mode: its number and what tells it apart —
    the platform coordinates that differ between the modes (lengths in ``unit``,
    angles in degrees; ``Mode 1: yaw 20.0°``), else the passive joints that do
    (``passive``: their names; ``shown``: each mode's values of them, rad)."""
    if len(modes) < 2:
        return [f"Mode {k + 1}" for k in range(len(modes))]
    values = np.array([[*m.platform[:3, 3], *np.degrees(matrix_to_rpy(m.platform[:3, :3]))]
                       for m in modes])
    labels = ["x", "y", "z", "roll", "pitch", "yaw"]
    units = [unit] * 3 + ["°"] * 3
    differ = [i for i in range(6) if np.ptp(values[:, i]) > 0.05]
    names = []
    for k, row in enumerate(values):
        parts = [f"{labels[i]} {_short(row[i])}{'' if units[i] == '°' else ' '}{units[i]}"
                 for i in differ]
        names.append(f"Mode {k + 1}" + (f": {', '.join(parts)}" if parts else ""))
    if len(set(names)) < len(names):  # the same platform pose: the legs differ
        q = np.array(shown)
        cols = [i for i, _ in enumerate(passive) if np.ptp(np.degrees(q[:, i])) > 0.05]
        names = [f"Mode {k + 1}: " + ", ".join(f"{passive[i]} {_short(np.degrees(q[k, i]))}°"
                                               for i in cols[:3]) for k in range(len(q))]
    return names


def model_data(robot: ParallelRobot) -> dict[str, Any]:
    """The closed chain: actuated joints (the sliders) with their ranges, passive
    joints, legs, platform, end effectors, mobility and the reference assembly."""
    names = robot.joint_names
    lim = {n: limit for n, limit in zip(names, robot.limits, strict=True)}
    joints = [{"name": n, "kind": lim[n].kind, "lower": lim[n].lower, "upper": lim[n].upper,
               "known": lim[n].known} for n in robot.actuated]
    home = robot.home()
    instances = [{"name": i.name, "kind": i.kind.value,
                  "type": i.module_type.name if i.module_type is not None else None,
                  "dh": i.dh is not None} for i in robot.instances]
    return {"kind": "closed chain", "name": robot.name, "dof": robot.dof,
            "canonical": to_unicode(robot.expression), "latex": to_latex(robot.expression),
            "length_unit": robot.units.length, "joints": joints, "all_joints": list(names),
            "actuated": list(robot.actuated), "passive": list(robot.passive),
            "legs": list(robot.legs), "platform": robot.platform,
            "end_effectors": list(robot.end_effectors), "instances": instances,
            "mobility": mobility_data(robot), "dh": {},
            "home": {"success": bool(home.success), "q": home.q.tolist(),
                     "q_actuated": home.q_actuated.tolist(), "reason": home.reason}}


def _assemble(robot: ParallelRobot, q: Array | None, q_full: Array | None,
              search: bool) -> ParallelFKResult:
    """FK at the actuated values ``q``: from the assembly ``q_full`` (the same assembly
    mode; when the loops do not close from it, the failure, saying so), with random
    starts when ``search`` (every mode found) or when no assembly is given."""
    if q is None and q_full is None:
        home = robot.home()
        if not search:
            return home
        q = home.q_actuated
        q_full = home.q
    if q is None:
        assert q_full is not None
        idx = [robot.joint_names.index(n) for n in robot.actuated]
        q = q_full[idx]
    if not search:
        near = robot.fkine(q, seeds=0, q0=q_full)
        if near.success:
            return near
        if q_full is not None:  # a move of the assembly shown: it never jumps to another
            # mode (a mechanism cannot, without being taken apart), and the search of
            # every mode is not run on each move (230-400 ms on stacked-3rpr, where a
            # drag past the assemblable range answered every move with it)
            return replace(near, reason=f"{near.reason}; not from the assembly mode shown "
                           f"(Find modes searches every mode)")
    return robot.fkine(q, seeds=SEARCH_STARTS, q0=q_full)


def scene_data(robot: ParallelRobot, q: Sequence[float] | None,
               q_full: Sequence[float] | None, search: bool, mode: int | None,
               poses_only: bool = False) -> dict[str, Any]:
    """The scene at the actuated values ``q`` (default: the reference assembly),
    assembled from ``q_full`` (the assembly shown) or, with ``search``, every assembly
    mode found; ``mode`` picks one of them. ``assembly`` tells which modes were found
    and the full ``q`` drawn; when the loops cannot be closed, ``assembly.success`` is
    False with the reason and the scene is of ``q_full`` (or of the reference).
    ``poses_only``: the shapes' world poses (``shape_poses``, the order of
    :func:`geometry_data`) instead of the shapes. The collisions of a closed chain are
    not checked (``checked`` False)."""
    qa = _vector(q, robot.dof, "q", robot.actuated)
    qf = _vector(q_full, len(robot.joint_names), "q_full", robot.joint_names)
    fk = _assemble(robot, qa, qf, search)
    modes = list(fk.modes)
    if mode is not None and not 0 <= mode < max(len(modes), 1):
        raise ModelError(f"assembly mode {mode + 1} does not exist; {len(modes)} were found")
    shown = modes[mode or 0].q if modes and fk.success else (
        qf if qf is not None else robot.home().q)
    s = closed_scene(robot, shown)
    mech = robot.mechanism
    platform, tools = mech.poses(mech.assembly(shown))
    idx = [robot.joint_names.index(n) for n in robot.actuated]
    shapes = (shape_records([sh.placed for sh in s.shapes], s.shape_poses()) if s.shapes
              else [])
    drawn: dict[str, Any] = ({"shape_poses": [r["pose"] for r in shapes]} if poses_only
                             else {"shapes": shapes})
    lists = scene_lists(s)
    if shapes:  # the same shapes as polygons: never drawn beside them
        lists["polygons"] = []
    return {
        **lists, **drawn,
        "collisions": {"in_collision": False, "colliding": [], "pairs": [], "checked": False,
                       "floor": False, "reason": "collisions of closed chains are not "
                       "checked"},
        "length_unit": robot.units.length, "q": shown[idx].tolist(),
        "tool": {ee: _pose(T) for ee, T in tools.items()},
        "assembly": {"success": bool(fk.success), "reason": fk.reason, "q": shown.tolist(),
                     "mode": (mode or 0) if fk.success else None,
                     "platform": _pose(platform),
                     "passive": {n: float(shown[robot.joint_names.index(n)])
                                 for n in robot.passive},
                     "modes": [{"platform": _pose(m.platform), "residual": float(m.residual),
                                "name": name}
                               for m, name in zip(modes, _mode_names(robot, modes),
                                                  strict=True)]},
    }


def _mode_names(robot: ParallelRobot, modes: Sequence[AssemblyMode]) -> list[str]:
    idx = [robot.joint_names.index(n) for n in robot.passive]
    return mode_names(modes, robot.units.length, list(robot.passive),
                      [np.asarray(m.q, dtype=np.float64)[idx] for m in modes])


def geometry_data(robot: ParallelRobot) -> dict[str, Any]:
    """The module shapes once (:func:`acdm.web.scene.geometry_data`)."""
    # collisions (the floor's too) are not checked for closed chains
    return {**shapes_geometry(closed_shapes(robot)[1]), "floor": False}


def mesh_data(robot: ParallelRobot) -> dict[str, Any]:
    """The meshes of the module shapes (:func:`acdm.web.api.mesh_data`)."""
    return meshes_of(closed_shapes(robot)[1])


def fk_data(robot: ParallelRobot, q: Sequence[float] | None,
            q_full: Sequence[float] | None) -> dict[str, Any]:
    """Tool and platform poses at the actuated values ``q`` (the assembly nearest
    ``q_full``)."""
    qa = _vector(q, robot.dof, "q", robot.actuated)
    qf = _vector(q_full, len(robot.joint_names), "q_full", robot.joint_names)
    fk = _assemble(robot, qa, qf, False)
    return {"q": fk.q_actuated.tolist(), "length_unit": robot.units.length,
            "success": bool(fk.success), "reason": fk.reason,
            "tool": {ee: _pose(T) for ee, T in fk.tool.items()},
            "platform": _pose(fk.platform), "q_full": fk.q.tolist()}


def ik_data(robot: ParallelRobot, xyz: Sequence[float], rpy: Sequence[float],
            q_full: Sequence[float] | None, end_effector: str | None,
            orientation: str = "full") -> dict[str, Any]:
    """IK of a tool pose (position in length unit, roll-pitch-yaw in rad) from the
    assembly ``q_full``: every joint, the actuated ones as ``q``; ``orientation`` as
    for a serial robot (:data:`acdm.web.wording.IK_MASKS`)."""
    T = np.asarray(pose(list(xyz), list(rpy)), dtype=np.float64)
    qf = _vector(q_full, len(robot.joint_names), "q_full", robot.joint_names)
    ee = end_effector if len(robot.end_effectors) > 1 else None
    mask = IK_MASKS[orientation]
    r = robot.ikine(T, end_effector=ee, q0=qf, mask=None if mask is None else list(mask))
    reached = None
    if r.success:
        mech = robot.mechanism
        tools = mech.poses(mech.assembly(r.q))[1]
        reached = _pose(tools[ee or robot.end_effectors[0]])
    return {"success": bool(r.success), "q": r.q_actuated.tolist(), "q_full": r.q.tolist(),
            "residual": float(r.residual), "reason": r.reason, "target": T.tolist(),
            "reached": reached, "summary": str(r)}


def symbolic_data(robot: ParallelRobot) -> dict[str, Any]:
    """The loop-closure equations: each leg's end frame ``E_i`` (carrier frame) equals
    the platform pose ``X`` times the leg's platform anchor."""
    from acdm.symbolic.latex import matrix_latex

    loops = robot.symbolic()
    eqs = [{"name": "X", "instance": None, "latex": matrix_latex(loops.platform)}]
    eqs += [{"name": f"E_{{{leg}}}", "instance": leg, "latex": matrix_latex(E)}
            for leg, E in zip(loops.legs, loops.ends, strict=True)]
    return {"end_effector": robot.end_effectors[0], "equations": eqs, "form": "loops",
            "symbols": [str(s) for s in loops.symbols]}
