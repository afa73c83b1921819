"""The model report of a closed-chain robot (``acdm model`` on a parallel or hybrid
robot): structure, legs and their joints, modules, mobility (both counts), the
reference assembly, its singularities, and (Markdown/LaTeX) the loop-closure
equations.
"""

from __future__ import annotations

from typing import Any

from acdm.algebra.printers import to_ascii, to_latex, to_unicode
from acdm.parallel.mobility import Mobility
from acdm.report.formatting import numeric, pose_text, table
from acdm.robots.closed import ParallelRobot

__all__ = ["mobility_data", "mobility_lines", "parallel_model_data", "parallel_model_report"]


def mobility_data(mob: Mobility) -> dict[str, Any]:
    """Both counts as JSON-ready data."""
    g, r = mob.grubler, mob.rank
    data: dict[str, Any] = {
        "mobility": mob.mobility, "note": mob.note,
        "grubler": {"mobility": g.mobility, "joint_dof": g.joint_dof, "loops": g.loops,
                    "lambda": g.lam, "space": g.space, "formula": g.formula()},
        "rank": None,
    }
    if r is not None:
        data["rank"] = {"mobility": r.mobility, "rank": r.rank, "unknowns": r.unknowns,
                        "platform_dof": r.platform_dof, "idle": r.idle, "locked": r.locked,
                        "actuated": r.actuated, "serial_dof": r.serial_dof}
    return data


def mobility_lines(mob: Mobility) -> list[str]:
    """Both counts as text lines."""
    lines = ["mobility:", f"  Grübler–Kutzbach: {mob.grubler.formula()}"]
    r = mob.rank
    if r is not None:
        serial = (f" + {r.serial_dof} serial joint(s) = {r.mobility}" if r.serial_dof else "")
        lines.append(f"  rank of the loop-closure Jacobian: {r.rank} of {r.unknowns} unknowns → "
                     f"{r.unknowns - r.rank}{serial} DOF (platform {r.platform_dof} DOF, "
                     f"idle {r.idle})")
    elif mob.grubler.loops:
        lines.append("  rank of the loop-closure Jacobian: unknown (no assembly found)")
    lines.append(f"  {mob.note}")
    return lines


def _leg_records(robot: ParallelRobot) -> list[dict[str, Any]]:
    """Each leg as JSON data: joints as a list of labels, ``dof`` a number, ``actuated``
    a list of names, ``ik`` ``"closed form"`` or ``"numeric"``."""
    records = []
    m = robot.model
    forms = robot.mechanism.closed_forms
    for arc, closed in zip(m.arcs, forms, strict=True):
        names = [t.name for t in arc.leg.terms()] if arc.leg is not None else \
            [robot.joint_names[j] for j in arc.local_joints]
        records.append({
            "leg": arc.name, "expression": None if arc.leg is None else to_unicode(arc.leg),
            "platform": m.platforms[arc.target], "joints": [g.label for g in arc.groups],
            "dof": sum(g.dof for g in arc.groups),
            "actuated": [n for n in names if n in robot.actuated],
            "ik": "closed form" if closed is not None else "numeric"})
    return records


def _legs(robot: ParallelRobot) -> list[list[str]]:
    return [[r["leg"], r["expression"] or "", r["platform"], " ".join(r["joints"]) or "(rigid)",
             str(r["dof"]), ", ".join(r["actuated"]) or "-", r["ik"]]
            for r in _leg_records(robot)]


_LEG_HEAD = ["leg", "expression", "platform", "joints", "DOF", "actuated", "IK"]


def _modules(robot: ParallelRobot) -> list[list[str]]:
    m = robot.model
    role = {i.name: "serial" for i in robot.instances}
    for cs in sorted(m.structure.sums, key=lambda c: c.depth):  # inner legs win
        for name, leg in zip(cs.leg_names, cs.legs, strict=True):
            role.update({t.name: f"leg {name}" for t in leg.terms()})
    for name in m.platforms:
        role[name] = "platform" if name == m.platform else "platform (inner)"
    passive = set(robot.passive)
    rows = []
    for inst in robot.instances:
        state = "-" if not inst.is_joint else ("passive" if inst.name in passive else "actuated")
        rows.append([inst.name, inst.kind.value, inst.module_type.name if inst.module_type else
                     "(none)", "explicit D-H" if inst.dh is not None else "catalog geometry",
                     role[inst.name], state])
    return rows


_MODULE_HEAD = ["instance", "kind", "type", "kinematics", "role", "joint"]


def parallel_model_data(robot: ParallelRobot) -> dict[str, Any]:
    """Everything the text report shows, as JSON-ready data (no symbolic equations:
    :meth:`ParallelRobot.symbolic` gives them)."""
    home = robot.home()
    sing = robot.singularities() if home.success else None
    return {
        "name": robot.name, "kind": "closed-chain",
        "expression": {"unicode": to_unicode(robot.expression),
                       "ascii": to_ascii(robot.expression), "latex": to_latex(robot.expression)},
        "units": {"length": robot.units.length, "angle": "rad"},
        "dof": robot.dof, "joints": list(robot.joint_names), "actuated": list(robot.actuated),
        "passive": list(robot.passive), "platform": robot.platform,
        "platforms": list(robot.platforms), "end_effectors": list(robot.end_effectors),
        "legs": _leg_records(robot),
        "modules": [{**dict(zip(_MODULE_HEAD, row, strict=True)),
                     "type": None if row[2] == "(none)" else row[2],
                     "joint": None if row[5] == "-" else row[5]} for row in _modules(robot)],
        "mobility": mobility_data(robot.mobility()),
        "reference": {"assembled": home.success, "q": home.q.tolist(),
                      "q_actuated": home.q_actuated.tolist(), "platform": home.platform.tolist(),
                      "tool": {k: v.tolist() for k, v in home.tool.items()},
                      "residual": home.residual},
        "singularities": None if sing is None else {
            "type_i": sing.type_i, "type_ii": sing.type_ii, "measure_i": sing.measure_i,
            "measure_ii": sing.measure_ii, "rank": sing.rank, "summary": sing.summary()},
    }


def _structure(robot: ParallelRobot) -> list[str]:
    m = robot.model
    lines = [f"structure: {len(m.structure.sums)} closed sum(s), "
             f"{sum(len(m.arcs_of(p)) - 1 for p in range(m.n_platforms))} independent loop(s)"]
    for cs in m.structure.sums:
        where = "the base" if cs.carrier is None else cs.carrier
        inner = f", inside a leg (depth {cs.depth})" if cs.depth else ""
        lines.append(f"  B · ({' + '.join(cs.leg_names)}) · {cs.platform}: legs on {where}"
                     f"{inner}")
    lines.append(f"  main platform: {robot.platform}; end effector(s): "
                 f"{', '.join(robot.end_effectors)}")
    lines.append("  spanning tree: " + ", ".join(
        f"{m.platforms[p]} hangs on leg {m.arcs[m.hangs[p]].name}" for p in range(m.n_platforms)))
    return lines


def _text(robot: ParallelRobot) -> str:
    home = robot.home()
    m = robot.model
    out = [f"robot {robot.name}: closed chain, {len(m.legs)} legs on {m.n_platforms} "
           f"platform(s) (main {robot.platform}), {robot.dof} actuated joints; lengths in "
           f"{robot.units.length}, angles in rad",
           "", "configuration (ACDM):", f"  {to_unicode(robot.expression)}",
           f"  {to_ascii(robot.expression)}", "", *_structure(robot), "", "legs:",
           table(_LEG_HEAD, _legs(robot)),
           "", "modules:", table(_MODULE_HEAD, _modules(robot)), ""]
    out += mobility_lines(robot.mobility())
    out += ["", "reference assembly" + ("" if home.success else " (NOT FOUND)") +
            f": residual {home.residual:.3g}"]
    out += ["  actuated: " + ", ".join(f"{n} = {numeric(v, 9)}" for n, v in
                                      zip(robot.actuated, home.q_actuated, strict=True))]
    out += [f"  platform pose ({robot.units.length}):", pose_text(home.platform, "    ")]
    if home.success:
        out += [f"  {robot.singularities().summary()}"]
    out += ["", "loop-closure equations: X_r · E_i(q) = X_p · A_i for each leg end i (base "
            "frame); exact sympy in ParallelRobot.symbolic(), written out by --markdown/--latex"]
    return "\n".join(out) + "\n"


def _equations(robot: ParallelRobot, lo: str, hi: str) -> list[str]:
    import sympy

    sym = robot.symbolic()
    lines = []
    for eq, leg in zip(sym.equations, sym.equation_legs, strict=True):
        lines += [lo, f"{sympy.latex(eq)} = 0 \\quad (\\text{{leg {sym.legs[leg]}}})", hi]
    return lines


def parallel_model_report(robot: ParallelRobot, fmt: str = "text") -> str:
    """The report as ``"text"``, ``"markdown"`` or ``"latex"``."""
    if fmt == "text":
        return _text(robot)
    body = _text(robot)
    if fmt == "markdown":
        out = [f"# {robot.name}", "", "```", body.rstrip(), "```", "",
               "## Loop-closure equations", "",
               "Platform pose $X = T(x_P, y_P, z_P) R_z(\\gamma_P) R_y(\\beta_P) R_x(\\alpha_P)$.",
               ""]
        out += _equations(robot, "$$", "$$")
        return "\n".join(out) + "\n"
    out = [r"\documentclass{article}", r"\usepackage{amsmath}",
           r"\usepackage[margin=2cm]{geometry}", r"\begin{document}",
           rf"\section*{{{robot.name}}}", rf"\[ {to_latex(robot.expression)} \]",
           r"\begin{verbatim}", *mobility_lines(robot.mobility()), r"\end{verbatim}",
           r"\subsection*{Loop-closure equations}"]
    out += _equations(robot, r"\begin{equation}", r"\end{equation}")
    out.append(r"\end{document}")
    return "\n".join(out) + "\n"

