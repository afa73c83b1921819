"""The library's messages in the page's words.

The library speaks to programmers and command lines: its IK advice names ``restarts``,
``q0`` and ``tol``, a robot file's errors give key paths (``branches.R7.joints``). The
page has none of these: it has a target, the joint sliders, the IK orientation choice
(*Full pose*, *Position only*, *Free yaw*) and the expression. The functions here
rewrite what the page shows; the numbers and the verdicts stay the library's.
"""

from __future__ import annotations

import re

__all__ = ["IK_MASKS", "ik_reason", "structural_message"]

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


def structural_message(message: str, key_path: tuple[object, ...] | list[object]) -> str:
    """A robot error without the file's key path in front (``branches.R7.joints: …``):
    the page shows an expression, not a file. The rest of the message is kept."""
    if key_path:
        where = ".".join(str(k) for k in key_path)
        if message.startswith(f"{where}: "):
            return message[len(where) + 2:]
    return message
