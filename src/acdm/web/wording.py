"""The library's messages in the page's words.

The library speaks to programmers and command lines: its IK advice names ``restarts``,
``q0`` and ``tol``, a robot file's errors give key paths (``branches.R7.joints``). The
page has none of these: it has a target, the joint sliders, the IK orientation choice
(*Full pose*, *Position only*, *Free yaw*) and the expression. The functions here
rewrite what the page shows; the numbers and the verdicts stay the library's.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

__all__ = ["IK_CHOICES", "IK_MASKS", "clean", "ik_reason", "key_words", "page_message",
           "snap_decimal", "snap_matrix"]

#: The page's IK orientation choices → the mask of :func:`acdm.ik.api.ikine`
#: (``x y z ωx ωy ωz``, base frame); ``None``: the whole pose.
IK_MASKS: dict[str, tuple[float, ...] | None] = {
    "full": None,
    "ignore": (1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
    "free-yaw": (1.0, 1.0, 1.0, 1.0, 1.0, 0.0),
}

#: The page's names of the choices (what its IK panel shows).
IK_CHOICES = {"full": "Full pose", "ignore": "Position only", "free-yaw": "Free yaw"}

_SOLVER_ADVICE = re.compile(
    r";?\s*no bound excludes the target, so it may be reachable: try more restarts "
    r"\(restarts=\d+ now\), a start q0 near a solution, or a looser tol")


def ik_reason(reason: str, success: bool, dof: int, orientation: str) -> str:
    """An IK verdict with advice the page can follow: another start (move the joints
    near the target, then *Solve*) and, for a robot of fewer than 6 joints asked for
    a full pose, the *Position only* and *Free yaw* choices."""
    if success:
        return reason
    text = _SOLVER_ADVICE.sub("", reason)
    advice = []
    if _SOLVER_ADVICE.search(reason):
        advice.append("nothing shows that the target is out of reach: move the joints "
                      "nearer to it and press Solve again")
    if dof < 6 and orientation == "full":
        advice.append(f"this robot has {dof} joints, too few to reach every full pose: "
                      f"choose '{IK_CHOICES['ignore']}' or '{IK_CHOICES['free-yaw']}'")
    elif dof < 6 and orientation == "free-yaw":
        advice.append(f"with {dof} joints even the tool's tilt may be out of reach: "
                      f"choose '{IK_CHOICES['ignore']}'")
    return "; ".join([text, *advice])


#: A robot file's top-level keys in the page's words (what its panels call them).
_KEYS = {"expression": "the expression", "modules": "the bindings",
         "branches": "the legs", "actuated": "the actuated joints",
         "attach": "the attachments", "platform_home": "the platform's home pose",
         "base": "the base pose", "tool": "the tool pose", "units": "the units",
         "catalogs": "the catalogs", "name": "the robot's name",
         "obstacles": "the obstacles", "convention": "the D-H convention"}


def key_words(key_path: Sequence[object]) -> str:
    """Where in a robot an error is, in the page's words rather than a file's key path
    (``branches.R7.platform`` → ``the leg starting at R7``, ``modules.R2.type`` →
    ``R2's binding``); ``""`` for an empty path.

    >>> key_words(("branches", "R7", "platform")), key_words(("modules", "R2", "type"))
    ('the leg starting at R7', "R2's binding")
    """
    if not key_path:
        return ""
    head, rest = str(key_path[0]), list(key_path[1:])
    if rest and isinstance(rest[0], str):
        if head == "branches":
            return f"the leg starting at {rest[0]}"
        if head == "modules":
            return f"{rest[0]}'s binding"
        if head == "attach":
            return f"where {rest[0]} is attached"
    return _KEYS.get(head, head)


_NO_BINDING = re.compile(r"instance\(s\) (?P<names>.+?) of the expression have no binding "
                         r"under 'modules'; add e\.g\. .*$")


def page_message(message: str) -> str:
    """A robot error's message with the robot file's syntax replaced by the page's
    controls (a missing binding is chosen in *Bindings*, not added under ``modules``)."""
    return _NO_BINDING.sub(lambda m: f"{m['names']} of the expression have no module type "
                           "yet: choose one for each in Bindings", message)


def clean(value: float, scale: float = 1.0) -> float:
    """``value`` with rounding noise and the sign of zero removed: 0.0 for
    ``|value| <= 1e-12 · scale`` (a reading of −0.00 means nothing).

    >>> clean(-1e-17), clean(-0.0), clean(-2.5)
    (0.0, 0.0, -2.5)
    """
    v = float(value)
    return 0.0 if abs(v) <= 1e-12 * scale else v


def snap_decimal(value: object) -> object:
    """A sympy rational with a long denominator shown as the short decimal it is
    within 1e-12 (relative) of — rounding noise of a module set's numbers
    (``747999999999997/10¹³`` → ``74.8`` = ``374/5``); any other value as it is."""
    import sympy

    if not isinstance(value, sympy.Rational) or value.q <= 10**6:
        return value
    f = float(value)
    for digits in range(1, 13):
        short = sympy.Rational(f"{f:.{digits}g}")
        if abs(float(short) - f) <= 1e-12 * max(1.0, abs(f)):
            return short
    return value


def snap_matrix(M: Any) -> Any:
    """:func:`snap_decimal` applied to every number of a sympy matrix."""
    import sympy

    swaps = {r: snap_decimal(r) for r in M.atoms(sympy.Rational)}
    return M.xreplace({k: v for k, v in swaps.items() if v is not k})
