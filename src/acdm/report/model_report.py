"""The model report: configuration, modules, D-H table, ``A_i``, ``T`` and home pose.

This is what ``acdm model`` prints (text), writes (``--markdown``/``--latex``) or
emits (``--format json``). Everything comes from the library's public API.

``T`` is shown as the symbolic model gives it (:attr:`SymbolicModel.factors`): one
matrix for an arm of up to about 7 joints, else a product ``F_1 ⋯ F_m`` of simplified
factors; ``expanded=True`` writes it in one matrix (:attr:`SymbolicModel.T`).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np

from acdm.algebra.printers import to_ascii, to_latex, to_unicode
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit
from acdm.report.formatting import pose_text, symbolic_matrix_text, symbolic_text, table
from acdm.robot import Robot
from acdm.symbolic.factored import Factor
from acdm.symbolic.latex import NOTATIONS, expr_latex, matrix_latex
from acdm.symbolic.model import SymbolicModel

__all__ = ["model_data", "model_report", "model_report_parts"]


def _limit_cells(lim: JointLimit, length_unit: str) -> tuple[str, str, str, str]:
    """Rated, peak, speed and range of one joint ("-" where unknown)."""
    def num(value: float | None, unit: str, factor: float = 1.0) -> str:
        return "-" if value is None else f"{value * factor:g} {unit}"

    effort = "N·m" if lim.kind == "R" else "N"
    if lim.kind == "R":
        return (num(lim.rated_effort, effort), num(lim.peak_effort, effort),
                num(lim.max_speed, "rpm", 60 / (2 * math.pi)),
                f"{math.degrees(lim.lower):g}..{math.degrees(lim.upper):g}°")
    return (num(lim.rated_effort, effort), num(lim.peak_effort, effort),
            num(lim.max_speed, f"{length_unit}/s"),
            f"{lim.lower:g}..{lim.upper:g} {length_unit}")


def _module_rows(robot: Robot) -> list[list[str]]:
    rows = []
    limits = {lim.name: lim for lim in robot.limits}
    for inst in robot.instances:
        mt = inst.module_type
        cells = [_limit_cells(limits[n], robot.units.length) for n in inst.joint_names
                 if n in limits and limits[n].known]
        # a module with several joints: each value once ("a | b" when they differ)
        rated, peak, speed, rng = (" | ".join(dict.fromkeys(c[i] for c in cells)) or "-"
                                   for i in range(4))
        mass = f"{mt.mass.mass_kg:g}" if mt is not None else "-"
        source = "explicit D-H" if inst.dh is not None else "catalog geometry"
        rows.append([inst.name, inst.kind.value, mt.name if mt else "(none)", mass, rated, peak,
                     speed, rng, source])
    return rows


_MODULE_HEAD = ["instance", "kind", "type", "mass kg", "rated", "peak", "max speed", "range",
                "kinematics"]


def _joint_record(lim: JointLimit, length_unit: str) -> dict[str, Any]:
    """One joint's limits as numbers, each key naming its unit (``None``: unknown)."""
    if lim.kind == "R":
        effort, speed, position = "Nm", "rad_s", "rad"
    else:
        effort, speed, position = "N", f"{length_unit}_s", length_unit
    return {"name": lim.name, "kind": lim.kind, f"rated_{effort}": lim.rated_effort,
            f"peak_{effort}": lim.peak_effort, f"max_speed_{speed}": lim.max_speed,
            f"lower_{position}": lim.lower, f"upper_{position}": lim.upper,
            "known": lim.known}


def _module_records(robot: Robot) -> list[dict[str, Any]]:
    """The modules table as JSON data: numbers as numbers, units in the keys."""
    limits = {lim.name: lim for lim in robot.limits}
    out = []
    for inst in robot.instances:
        mt = inst.module_type
        out.append({
            "instance": inst.name, "kind": inst.kind.value,
            "type": mt.name if mt is not None else None,
            "mass_kg": float(mt.mass.mass_kg) if mt is not None else None,
            "kinematics": "explicit D-H" if inst.dh is not None else "catalog geometry",
            "joints": [_joint_record(limits[n], robot.units.length) for n in inst.joint_names
                       if n in limits]})
    return out


def _symbolic(robot: Robot, ee: int) -> SymbolicModel:
    return robot.symbolic(end_effector=ee if len(robot.end_effectors) > 1 else None)


def _factors(sym: SymbolicModel, expanded: bool, progress: bool | None = False
             ) -> tuple[Factor, ...]:
    """The factors of ``T`` to show: the model's, or ``T`` in one matrix."""
    factors = sym.factored(progress=progress)
    if expanded and len(factors) > 1:
        return (Factor(1, len(sym.A), sym.expanded(progress=progress),
                       base=factors[0].base, tool=factors[-1].tool),)
    return factors


def _rows(M: Any) -> list[list[str]]:
    return [[str(v) for v in M.row(r)] for r in range(4)]


def model_data(robot: Robot, *, expanded: bool = False) -> dict[str, Any]:
    """Everything :func:`model_report` shows, as JSON-ready data.

    Per end effector, ``T`` is the 4×4 matrix when it is one factor (or ``expanded``),
    else ``None``; ``T_factors`` always lists the factors whose product it is.
    """
    data: dict[str, Any] = {
        "name": robot.name,
        "expression": {"unicode": to_unicode(robot.expression),
                       "ascii": to_ascii(robot.expression),
                       "latex": to_latex(robot.expression)},
        "dof": robot.dof, "units": {"length": robot.units.length, "angle": "rad"},
        "joints": list(robot.joint_names),
        "modules": _module_records(robot),
        "end_effectors": [],
    }
    for ee, name in enumerate(robot.end_effectors):
        key = ee if len(robot.end_effectors) > 1 else None
        sym = _symbolic(robot, ee)
        factors = _factors(sym, expanded)
        home = robot.fkine(np.zeros(robot.dof), key)
        data["end_effectors"].append({
            "name": name,
            "dh_table": robot.dh_table(key).to_dict(),
            "A": {f"A_{i}": {"instance": n, "matrix": _rows(A)}
                  for i, (n, A) in enumerate(zip(sym.names, sym.A, strict=True), start=1)},
            "T": _rows(factors[0].matrix) if len(factors) == 1 else None,
            "T_factors": [{"product": f.text, "first": f.first, "last": f.last,
                           "base": f.base, "tool": f.tool, "matrix": _rows(f.matrix)}
                          for f in factors],
            "symbols": [str(s) for s in sym.symbols],
            "offsets": [str(o) for o in sym.offsets],
            "home_pose": home.tolist(),
        })
    return data


def _entries(name: str, M: Any, notation: str = "paper") -> list[str]:
    return [f"  {name}[{r + 1},{c + 1}] = {symbolic_text(M[r, c], notation)}"
            for r in range(3) for c in range(4)]


def _t_text(sym: SymbolicModel, title: str, expanded: bool, progress: bool | None,
            notation: str = "paper") -> list[str]:
    factors = _factors(sym, expanded, progress)
    product = f"A_1 ⋯ A_{len(sym.A)}"
    if len(factors) == 1:
        return ["", f"T = {product}{title}, entry by entry:",
                *_entries("T", factors[0].matrix, notation)]
    names = " · ".join(f"F_{k}" for k in range(1, len(factors) + 1))
    out = ["", f"T = {product} = {names}{title}: a product of {len(factors)} factors, each "
           "multiplied out and simplified (--expanded writes T in one matrix)"]
    for k, f in enumerate(factors, start=1):
        out += ["", f"F_{k} = {f.text}, entry by entry:", *_entries(f"F_{k}", f.matrix, notation)]
    return out


def model_report_parts(robot: Robot, *, expanded: bool = False,
                       progress: bool | None = False, notation: str = "paper"
                       ) -> Iterator[str]:
    """The text report in pieces, each as soon as it is computed: the configuration,
    modules, D-H table and ``A_i`` first, then ``T`` (the part that takes time, with a
    progress bar on standard error when ``progress``) and the home pose; sines and
    cosines in ``notation`` (:data:`acdm.symbolic.latex.NOTATIONS`)."""
    yield "\n".join([
        f"robot {robot.name}: {robot.dof} DOF, lengths in {robot.units.length}, angles in rad",
        "", "configuration (ACDM):", f"  {to_unicode(robot.expression)}",
        f"  {to_ascii(robot.expression)}", "", "modules:",
        table(_MODULE_HEAD, _module_rows(robot))]) + "\n"
    for ee, name in enumerate(robot.end_effectors):
        key = ee if len(robot.end_effectors) > 1 else None
        sym = _symbolic(robot, ee)
        title = f" (end effector {name})" if key is not None else ""
        out = ["", f"modified D-H table{title}:", robot.dh_table(key).to_text()]
        out += ["", f"transforms A_i (θ_i: joint angle with its D-H offset){title}:"]
        for i, (n, A) in enumerate(zip(sym.names, sym.A, strict=True), start=1):
            out += [f"A_{i} ({n}) =", symbolic_matrix_text(A, notation=notation)]
        yield "\n".join(out) + "\n"
        out = _t_text(sym, title, expanded, progress, notation)
        out += ["", f"home pose (q = 0){title}:",
                pose_text(robot.fkine(np.zeros(robot.dof), key))]
        yield "\n".join(out) + "\n"


def _equations(robot: Robot, ee: int, display: tuple[str, str], expanded: bool,
               notation: str = "paper") -> list[str]:
    sym = _symbolic(robot, ee)
    lo, hi = display
    lines = []
    for i, A in enumerate(sym.A, start=1):
        lines += [lo, f"A_{{{i}}} = {matrix_latex(A, notation=notation)}", hi]
    product = " ".join(f"A_{{{i}}}" for i in range(1, len(sym.A) + 1))
    factors = _factors(sym, expanded)
    if len(factors) == 1:
        named = [("T", factors[0])]
        lines += [lo, f"T = {product}", hi]
    else:
        named = [(f"F_{{{k}}}", f) for k, f in enumerate(factors, start=1)]
        lines += [lo, f"T = {product} = " + " ".join(n for n, _ in named), hi]
    for name, f in named:
        if name != "T":
            lines += [lo, f"{name} = {f.latex}", hi]
        for r in range(3):
            for c in range(4):
                entry = expr_latex(f.matrix[r, c], notation)
                lines += [lo, f"{name}_{{{r + 1}{c + 1}}} = {entry}", hi]
    return lines


def _markdown(robot: Robot, expanded: bool, notation: str = "paper") -> str:
    out = [f"# {robot.name}", "",
           f"{robot.dof} DOF; lengths in {robot.units.length}, angles in rad.",
           "", "## Configuration", "", f"$$ {to_latex(robot.expression)} $$", "",
           f"`{to_ascii(robot.expression)}`", "", "## Modules", ""]
    out += ["| " + " | ".join(_MODULE_HEAD) + " |", "|" + "---|" * len(_MODULE_HEAD)]
    out += ["| " + " | ".join(row) + " |" for row in _module_rows(robot)]
    for ee, name in enumerate(robot.end_effectors):
        key = ee if len(robot.end_effectors) > 1 else None
        suffix = f" — end effector {name}" if key is not None else ""
        out += ["", f"## Modified D-H table{suffix}", "", robot.dh_table(key).to_markdown(), "",
                f"## Transforms{suffix}", "", "θ_i is the joint angle with its D-H offset.", ""]
        out += _equations(robot, ee, ("$$", "$$"), expanded, notation)
        out += ["", f"## Home pose (q = 0){suffix}", "", "```",
                pose_text(robot.fkine(np.zeros(robot.dof), key)), "```"]
    return "\n".join(out) + "\n"


def _latex_document(robot: Robot, expanded: bool, notation: str = "paper") -> str:
    out = [r"\documentclass{article}", r"\usepackage{amsmath}",
           r"\usepackage[margin=2cm]{geometry}",
           r"\begin{document}", rf"\section*{{{robot.name}}}",
           rf"{robot.dof} DOF; lengths in {robot.units.length}, angles in rad.",
           r"\subsection*{Configuration}", rf"\[ {to_latex(robot.expression)} \]"]
    for ee, name in enumerate(robot.end_effectors):
        key = ee if len(robot.end_effectors) > 1 else None
        suffix = f" (end effector {name})" if key is not None else ""
        out += [rf"\subsection*{{Modified D-H table{suffix}}}", robot.dh_table(key).to_latex(),
                rf"\subsection*{{Transforms{suffix}}}"]
        out += _equations(robot, ee, (r"\begin{equation}", r"\end{equation}"), expanded,
                          notation)
    out.append(r"\end{document}")
    return "\n".join(out) + "\n"


def model_report(robot: Robot, fmt: str = "text", *, expanded: bool = False,
                 notation: str = "paper") -> str:
    """The model report as ``"text"``, ``"markdown"`` or ``"latex"`` (``expanded``: ``T``
    in one matrix, see :attr:`SymbolicModel.T`; ``notation``: how sines and cosines of
    the joint angles are written, ``paper`` ``sθ1``, ``short`` ``s1`` or ``sympy``,
    :data:`acdm.symbolic.latex.NOTATIONS`)."""
    if notation not in NOTATIONS:
        raise ModelError(f"notation must be one of {', '.join(NOTATIONS)}, got {notation!r}")
    if fmt == "markdown":
        return _markdown(robot, expanded, notation)
    if fmt == "latex":
        return _latex_document(robot, expanded, notation)
    return "".join(model_report_parts(robot, expanded=expanded, notation=notation))
