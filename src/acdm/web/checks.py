"""What the page's joint-level check says: a verdict that claims only what was checked.

A joint whose rated torque is unknown (a CoBRA module set gives peak torques only) is
not "within its rated load": it was not checked against one. The verdict says how many
joints were checked, which were over, and, for joints with a peak torque only, whether
the load is within that peak (each such joint gets ``peak_check``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

__all__ = ["torque_verdict"]


def _names(names: Sequence[str]) -> str:
    return ", ".join(names)


def torque_verdict(joints: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """``verdict`` (a sentence), ``checked`` (joints with a rated torque) and
    ``rated_unknown`` for the joint records of a rating report (``status`` ``ok``,
    ``over rated``, ``over peak`` or ``unknown``); each unknown-rated joint with a
    known peak gets ``peak_check`` (``within peak`` or ``over peak``).

    >>> torque_verdict([{"name": "R1", "status": "unknown", "torque": 2.0,
    ...                  "rated": None, "peak": None}])["verdict"]
    'no joint has a rated torque to check against (R1: unknown); the loads are shown unchecked'
    """
    checked = [j for j in joints if j["status"] != "unknown"]
    over = [j["name"] for j in checked if j["status"] in ("over rated", "over peak")]
    unknown = [j for j in joints if j["status"] == "unknown"]
    peak_over = []
    for j in unknown:
        if j.get("peak") is not None:
            j["peak_check"] = ("within peak" if abs(j["torque"]) <= j["peak"]
                               else "over peak")
            if j["peak_check"] == "over peak":
                peak_over.append(j["name"])
    parts = []
    if over:
        parts.append(f"over the rated torque: {_names(over)}")
    elif checked:
        parts.append("all joints within their rated load" if not unknown else
                     f"the {len(checked)} joints with a rated torque are within it")
    if unknown:
        with_peak = [j["name"] for j in unknown if j.get("peak") is not None]
        if not checked:
            lead = "no joint has a rated torque to check against"
        else:
            lead = f"{_names([j['name'] for j in unknown])} have no rated torque"
        if with_peak and peak_over:
            parts.append(f"{lead}; over the peak torque: {_names(peak_over)}")
        elif with_peak:
            parts.append(f"{lead}; {'all' if len(with_peak) == len(unknown) else 'those'} "
                         "with a peak torque are within it")
        elif not checked:
            parts.append(f"{lead} ({_names([j['name'] for j in unknown])}: unknown); "
                         "the loads are shown unchecked")
        else:
            parts.append(lead)
    return {"verdict": "; ".join(parts) or "no joints", "checked": len(checked),
            "rated_unknown": [j["name"] for j in unknown]}
