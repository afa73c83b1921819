"""D-H table import: a standard or modified (Craig) D-H table becomes an acdm robot.

A table is CSV (a header row, then one row per joint; ``#`` starts a comment line)::

    type, alpha, a, d, theta, module
    R,    0,     0, 420, 0,    Type1
    R,    pi/2,  0, 0,   pi/2, Type1

or YAML::

    convention: modified          # or standard (or give it on the command line)
    units: {length: mm, angle: rad}
    joints:
      - {type: R, alpha: 0, a: 0, d: 420, theta: 0, module: Type1}

Columns: ``type`` ``R`` (default) or ``D``; ``alpha``, ``a``, ``d``, ``theta`` (angles in
rad, or with ``deg``; exact expressions such as ``pi/2`` are kept exact); ``module``
(optional) a catalog type giving the joint's mass and ratings. ``theta`` (R) and ``d``
(D) are the offsets the joint variable adds to.

Conventions. *Modified* (Craig), the paper's: row ``i`` is ``alpha_{i-1}, a_{i-1}, d_i,
theta_i`` and ``A_i = RotX(alpha)·TransX(a)·RotZ(theta)·TransZ(d)``. *Standard*: row ``i``
is ``A_i = RotZ(theta_i)·TransZ(d_i)·TransX(a_i)·RotX(alpha_i)``. A standard table is
converted exactly: since ``TransX(a)·RotX(alpha)`` of row ``i`` is the start of the
modified row ``i+1``, modified row ``i`` takes ``alpha, a`` of standard row ``i-1`` (zero
for the first) and ``theta, d`` of standard row ``i``; the last row's ``a, alpha`` become
the tool transform. Both tables give the same tool pose.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from acdm.algebra.ast import Kind, Term, serial
from acdm.catalog import Catalog, Pose, builtin_catalog
from acdm.description import Binding, DHParams, RobotDescription, Units, describe
from acdm.documents.files import read_limited
from acdm.documents.yamlsource import MAX_BYTES, load_document
from acdm.errors import AcdmError, ParseError, TableError, quote, shorten
from acdm.exact import Real, input_problem, parse_input

__all__ = ["CONVENTIONS", "DHRow", "dh_description", "import_dh_table", "read_dh_table",
           "standard_to_modified"]

CONVENTIONS = ("standard", "modified")
_COLUMNS = {"type": "type", "kind": "type", "alpha": "alpha", "α": "alpha", "a": "a",
            "d": "d", "theta": "theta", "θ": "theta", "module": "module", "name": "name"}


@dataclass(frozen=True)
class DHRow:
    """One joint of a D-H table (exact values; angles rad, lengths the table's unit)."""

    kind: Kind
    alpha: Real
    a: Real
    d: Real
    theta: Real
    module: str | None = None


def standard_to_modified(rows: Sequence[DHRow]) -> tuple[tuple[DHRow, ...], Pose]:
    """Convert a standard D-H table to the modified one plus a tool pose (exact).

    >>> z = Real(0)
    >>> rows, tool = standard_to_modified([DHRow(Kind.R, Real(pi=1) / 2, Real(100), z, z)])
    >>> (rows[0].alpha, rows[0].a), (tool.xyz[0], tool.rpy[0])
    ((Real('0'), Real('0')), (Real('100'), Real('pi/2')))
    """
    out = []
    alpha, a = Real(0), Real(0)
    for row in rows:
        out.append(DHRow(row.kind, alpha, a, row.d, row.theta, row.module))
        alpha, a = row.alpha, row.a
    return tuple(out), Pose((a, Real(0), Real(0)), (alpha, Real(0), Real(0)))


def _real(text: object, where: tuple[str | int, ...], path: str, line: int | None,
          angle: bool, degrees: bool) -> Real:
    if isinstance(text, bool) or text is None:
        raise TableError(f"{quote(text)} is not a number", path=path, key_path=where, line=line)
    try:
        if isinstance(text, int | float):
            problem = input_problem(text)
            if problem is not None:
                raise ValueError(problem)
            value = Real.of(text)
            explicit = False
        else:
            s = str(text).strip() or "0"
            value = parse_input(s, angle=angle)
            explicit = s.endswith(("deg", "°", "rad"))
    except (ParseError, ValueError, TypeError) as exc:
        detail = exc.message if isinstance(exc, ParseError) else str(exc)
        raise TableError(f"{quote(text)}: {detail}", path=path, key_path=where, line=line) from None
    if angle and degrees and not explicit and value.is_rational:
        from fractions import Fraction

        value = Real(pi=value.rational * Fraction(1, 180))
    return value


def _row(raw: Mapping[str, object], index: int, path: str, line: int | None,
         degrees: bool) -> DHRow:
    where: tuple[str | int, ...] = ("joints", index)
    kind_text = str(raw.get("type") or "R").strip().upper()
    if kind_text not in ("R", "D"):
        raise TableError(f"joint type {quote(kind_text)} must be R or D", path=path,
                         key_path=(*where, "type"), line=line)
    values = {k: _real(raw.get(k, 0), (*where, k), path, line, k in ("alpha", "theta"),
                       degrees) for k in ("alpha", "a", "d", "theta")}
    module = raw.get("module")
    return DHRow(Kind(kind_text), values["alpha"], values["a"], values["d"], values["theta"],
                 str(module).strip() if module not in (None, "") else None)


def _read_csv(text: str, path: str, degrees: bool) -> list[DHRow]:
    lines = [(n + 1, line) for n, line in enumerate(text.splitlines())
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise TableError("the table is empty (a header row and one row per joint needed)",
                         path=path)
    reader = csv.reader(io.StringIO("\n".join(line for _, line in lines)), skipinitialspace=True)
    rows = list(reader)
    header = [h.strip().lower() for h in rows[0]]
    unknown = [h for h in header if h not in _COLUMNS]
    if unknown:
        raise TableError(f"unknown column {quote(unknown[0])}; columns: type, alpha, a, d, theta, "
                         "module", path=path, key_path=("header",), line=lines[0][0])
    keys = [_COLUMNS[h] for h in header]
    out = []
    for k, (cells, (line, _)) in enumerate(zip(rows[1:], lines[1:], strict=True)):
        if len(cells) != len(keys):
            raise TableError(f"row has {len(cells)} cells, the header {len(keys)}", path=path,
                             key_path=("joints", k), line=line)
        out.append(_row(dict(zip(keys, cells, strict=True)), k, path, line, degrees))
    return out


@dataclass(frozen=True)
class DHTable:
    """A read table: rows, convention (``None`` if the file does not say), units."""

    rows: tuple[DHRow, ...]
    convention: str | None
    units: Units


def read_dh_table(source: str | os.PathLike[str], *, text: str | None = None,
                  length_unit: str = "mm", angle_unit: str = "rad") -> DHTable:
    """Read a CSV (``.csv``) or YAML table; ``length_unit``/``angle_unit`` apply to CSV
    (a YAML table may give ``units``)."""
    path = str(source)
    suffix = Path(path).suffix.lower()
    if text is None:
        raw = read_limited(source, MAX_BYTES, error=TableError)
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise TableError(f"not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset "
                             f"{exc.start})", path=shorten(path, 200)) from None
    if suffix == ".csv":
        rows = _read_csv(text, path, angle_unit == "deg")
        return DHTable(tuple(rows), None, Units(length_unit, angle_unit))
    doc = load_document(text if "\n" in text else text + "\n", error=TableError, name=path)
    data = doc.data
    if not isinstance(data, Mapping) or not isinstance(data.get("joints"), list):
        raise TableError("a YAML D-H table needs a 'joints' list", path=path)
    units_raw: Any = data.get("units") or {}
    units = Units(str(units_raw.get("length", length_unit)), str(units_raw.get("angle",
                                                                               angle_unit)))
    if units.length not in ("mm", "cm", "m") or units.angle not in ("rad", "deg"):
        raise TableError(f"units {quote(units_raw)}: length mm, cm or m; angle rad or deg",
                         path=path, key_path=("units",))
    convention = data.get("convention")
    if convention is not None and convention not in CONVENTIONS:
        raise TableError(f"convention {quote(convention)} must be standard or modified", path=path,
                         key_path=("convention",), line=doc.locate(("convention",))[0])
    rows = []
    for k, raw in enumerate(data["joints"]):
        line = doc.locate(("joints", k))[0]
        if not isinstance(raw, Mapping):
            raise TableError("each joint must be a mapping {type, alpha, a, d, theta}",
                             path=path, key_path=("joints", k), line=line)
        extra = [key for key in raw if key not in ("type", "alpha", "a", "d", "theta", "module")]
        if extra:
            raise TableError(f"unknown key {quote(extra[0])}; keys: type, alpha, a, d, theta, "
                             "module",
                             path=path, key_path=("joints", k, str(extra[0])), line=line)
        rows.append(_row(raw, k, path, line, units.angle == "deg"))
    return DHTable(tuple(rows), convention, units)


def dh_description(name: str, rows: Sequence[DHRow], convention: str, units: Units, *,
                   catalog: Catalog | None = None, path: str = "<table>") -> RobotDescription:
    """A robot description from D-H rows (``R1 · R2 · …`` with explicit ``dh``)."""
    if convention not in CONVENTIONS:
        raise TableError(f"convention {quote(convention)} must be standard or modified", path=path)
    if not rows:
        raise TableError("the table has no joints", path=path)
    tool = None
    if convention == "standard":
        rows, tool = standard_to_modified(rows)
    terms = [Term(row.kind, i + 1) for i, row in enumerate(rows)]
    bindings = {t.name: Binding(type=row.module, kind=None if row.module else row.kind,
                                dh=DHParams(row.alpha, row.a, row.d, row.theta))
                for t, row in zip(terms, rows, strict=True)}
    try:
        return describe(name, serial(*terms), bindings, catalog or builtin_catalog(),
                        units=units, tool=tool, path=path)
    except AcdmError as exc:
        raise TableError(str(exc), path=path) from None


def import_dh_table(source: str | os.PathLike[str], *, convention: str | None = None,
                    text: str | None = None, name: str | None = None,
                    length_unit: str = "mm", angle_unit: str = "rad",
                    catalog: Catalog | None = None) -> RobotDescription:
    """Read a D-H table and build its robot description.

    Args:
        source: The table file (``.csv``, ``.yaml``/``.yml``), or its name for ``text``.
        convention: ``"standard"`` or ``"modified"``; needed unless the (YAML) file says;
            must agree with the file when both say.
        text: The file's content, if already read.
        name: Robot name (default: the file's stem).
        length_unit: Length unit of a CSV table.
        angle_unit: Angle unit of a CSV table.
        catalog: Where ``module`` names are looked up (default: the built-in catalog).

    >>> table = "type,alpha,a,d,theta\\nR,0,0,420,0\\nR,pi/2,0,0,pi/2\\n"
    >>> desc = import_dh_table("t.csv", convention="modified", text=table)
    >>> str(desc.expression), desc.instances[1].dh.alpha
    ('R¹ · R²', Real('pi/2'))
    """
    table = read_dh_table(source, text=text, length_unit=length_unit, angle_unit=angle_unit)
    path = str(source)
    if convention is not None and table.convention is not None and convention != table.convention:
        raise TableError(f"the file says convention {quote(table.convention)} but "
                         f"{quote(convention)} "
                         "was asked for", path=path, key_path=("convention",))
    chosen = convention or table.convention
    if chosen is None:
        raise TableError("say which D-H convention the table uses: standard or modified "
                         "(--convention)", path=path)
    return dh_description(name or Path(path).stem, table.rows, chosen, table.units,
                          catalog=catalog, path=path)
