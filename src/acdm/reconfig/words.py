"""A build plan's operations in a technician's words (:mod:`acdm.reconfig.plan`).

Where a module goes (``surface 2 of R4``, ``the base``, an anchor pose), a change of
joint type said as such (``make the joint between R4 and R5 intersecting (×)``), and
a change of explicit D-H parameters with its old and new values
(``a 150 → 200 mm``).

>>> from fractions import Fraction
>>> from acdm.description import DHParams
>>> from acdm.exact.real import Real
>>> dh_change(DHParams(Real(0), Real(150), Real(0), Real(0)),
...           DHParams(Real(pi=Fraction(1, 2)), Real(200), Real(0), Real(0)), "mm")
'alpha 0 → pi/2 rad, a 150 → 200 mm'
"""

from __future__ import annotations

from acdm.catalog.types import Pose
from acdm.description import DHParams
from acdm.reconfig.assembly import CROSS, LOOP, SERIAL, Join

__all__ = ["dh_change", "place", "pose_text", "turn_text"]


def pose_text(p: Pose) -> str:
    """``(x, y, z)`` or ``(x, y, z; rpy r, p, y)``."""
    xyz = ", ".join(f"{float(v):g}" for v in p.xyz)
    if all(float(v) == 0 for v in p.rpy):
        return f"({xyz})"
    return f"({xyz}; rpy " + ", ".join(f"{float(v):.4g}" for v in p.rpy) + ")"


def place(at: int | Pose | None, style: str, onto: int | Pose | None, parent: str | None
          ) -> str:
    """Where a module is mounted, in words."""
    where = ("the base" if parent is None else parent) if at is None else (
        f"surface {at} of {parent or 'the base'}" if isinstance(at, int)
        else f"the anchor {pose_text(at)} on {parent or 'the base'}")
    how = {SERIAL: "", CROSS: " (× : axes through one point)", LOOP: " (platform"}[style]
    if style == LOOP:
        how += "" if onto is None else (f" surface {onto}" if isinstance(onto, int)
                                        else f" anchor {pose_text(onto)}")
        how += ")"
    return where + how


def _value(v: object) -> str:
    text = str(v)
    try:
        return f"{float(text):g}"
    except ValueError:
        return text


def dh_change(old: DHParams | None, new: DHParams | None, unit: str) -> str:
    """The D-H values that change, ``name old → new unit`` (``""`` when none does)."""
    if old is None or new is None:
        return ""
    out = []
    for name, u in (("alpha", "rad"), ("a", unit), ("d", unit), ("theta", "rad")):
        a, b = getattr(old, name), getattr(new, name)
        if a != b:
            out.append(f"{name} {_value(a)} → {_value(b)} {u}")
    return ", ".join(out)


def _style(style: str) -> str:
    return {SERIAL: "face to face (·)", CROSS: "intersecting (×)",
            LOOP: "the platform's (loop)"}[style]


def _dh(dh: DHParams, unit: str) -> str:
    return ", ".join(f"{n} {_value(getattr(dh, n))} {'rad' if n in ('alpha', 'theta') else unit}"
                     for n in ("alpha", "a", "d", "theta"))


def turn_text(ja: Join, jb: Join, dh_old: DHParams | None, dh_new: DHParams | None,
              unit: str) -> str:
    """A turn in words: the surface it moves to, the joint type it becomes, the D-H
    values it changes — only what changes."""
    parts = []
    if ja.at != jb.at:
        parts.append(f"turn {ja.child} from {place(ja.at, SERIAL, None, ja.parent)} to "
                     f"{place(jb.at, SERIAL, None, ja.parent)}")
    if ja.style != jb.style and LOOP in (ja.style, jb.style):
        parts.append(f"seat {ja.child} on {place(jb.at, jb.style, jb.onto, ja.parent)}"
                     if jb.style == LOOP else
                     f"mount {ja.child} on {place(jb.at, jb.style, None, ja.parent)}, no "
                     "longer as a platform")
    elif ja.style != jb.style:
        parts.append(f"make the joint between {ja.parent or 'the base'} and {ja.child} "
                     + _style(jb.style))
    elif ja.onto != jb.onto:
        parts.append(f"move {ja.child}'s seat to {place(jb.at, jb.style, jb.onto, ja.parent)}")
    if dh_old != dh_new:
        where = place(jb.at, jb.style, jb.onto, ja.parent)
        if dh_old is not None and dh_new is not None and parts:
            parts[-1] += f", per its new D-H parameters ({dh_change(dh_old, dh_new, unit)})"
        elif dh_old is not None and dh_new is not None:
            parts.append(f"re-mount {ja.child} on {where} per its new D-H parameters "
                         f"({dh_change(dh_old, dh_new, unit)})")
        elif dh_new is not None:
            parts.append(f"re-mount {ja.child} on {where} per its D-H parameters "
                         f"({_dh(dh_new, unit)}), not by its type's surfaces")
        elif parts:
            assert dh_old is not None
            parts[-1] += f", by its type's surfaces (was per D-H {_dh(dh_old, unit)})"
        else:
            assert dh_old is not None
            parts.append(f"re-mount {ja.child} on {where} by its type's surfaces (was per "
                         f"D-H {_dh(dh_old, unit)})")
    if not parts:
        return f"re-seat {ja.child} on {place(jb.at, jb.style, jb.onto, ja.parent)}"
    return "; ".join(parts)
