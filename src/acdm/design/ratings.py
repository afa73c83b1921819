"""Ratings a module set does not give: unknown, not failures.

A CoBRA module database gives each joint's peak torque, no rated (continuous) one. The
search's torque check keeps ``|τ| ≤ (1 − torque_margin) · rated``; for a joint whose
rated torque is unknown it cannot be made, so it is *skipped* for that joint (the
other joints are still checked) and the search says so (:func:`skipped_checks`, shown
with the results). A task that *asks* for something of an unknown rating — a
``torque_margin`` above 0, or the objective ``torque_margin`` — is refused before the
search starts (:func:`check_ratings`), with the modules concerned.

>>> from acdm.design.inventory import load_inventory
>>> from acdm.design.task import load_task
>>> inv = load_inventory({"modules": {"Type1": 1}, "dof": 1})
>>> skipped_checks(inv, load_task({"targets": [{"xyz": [0, 0, 500]}]}))
()
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.design.inventory import Inventory
from acdm.design.task import Task
from acdm.errors import FileError

__all__ = ["check_ratings", "known_margin", "skipped_checks", "unrated_types", "worst_known"]

Array = NDArray[np.float64]


def unrated_types(inv: Inventory) -> tuple[str, ...]:
    """The inventory's joint module types (count > 0) with a joint of unknown rated
    torque, in inventory order."""
    return tuple(s.type for s in inv.stock if s.count > 0 and s.is_joint and s.unrated)


def _names(types: tuple[str, ...]) -> str:
    return ", ".join(repr(t) for t in types)


def check_ratings(inv: Inventory, task: Task) -> None:
    """Refuse a task that asks for a margin on, or an objective of, an unknown rating.

    Raises:
        FileError: (the task file, key ``torque_margin`` or ``objectives``) what is
            asked, of which module types, and what the task could say instead.
    """
    unrated = unrated_types(inv)
    if not unrated:
        return
    why = (f"the rated torque of {_names(unrated)} is unknown (the module database gives "
           "none: CoBRA databases give peak torques only)")
    if task.torque_margin > 0:
        raise FileError(f"the task keeps {task.torque_margin:.0%} of every rated torque in "
                        f"reserve, but {why}; set 'torque_margin: 0' (the torque check is "
                        "then skipped for those joints)", path=task.path,
                        key_path=("torque_margin",))
    if "torque_margin" in task.objectives:
        raise FileError(f"the objective 'torque_margin' compares rated torques, but {why}; "
                        "drop it from 'objectives' (the default objectives include it)",
                        path=task.path, key_path=("objectives",))


def skipped_checks(inv: Inventory, task: Task) -> tuple[str, ...]:
    """What the search leaves unchecked, and why (one sentence each)."""
    unrated = unrated_types(inv)
    if not unrated:
        return ()
    return (f"torque check skipped for the joints of {_names(unrated)}: rated torque "
            "unknown (the module database gives none)",)


def worst_known(row: Array) -> int:
    """Index of the largest known ``|τ| / rated`` of ``row`` (NaN: rating unknown), or
    ``-1`` when none is known."""
    known = np.where(np.isnan(row), -np.inf, row)
    return int(np.argmax(known)) if np.isfinite(known).any() else -1


def known_margin(ratios: Array) -> float | None:
    """``1 − max |τ| / rated`` over the known ratings (rounded to 1e-12), or ``None``
    when no joint's rating is known."""
    if ratios.size == 0 or np.isnan(ratios).all():
        return None
    return round(1.0 - float(np.nanmax(ratios)), 12)
