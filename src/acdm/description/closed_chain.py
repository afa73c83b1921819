"""Checks of the closed-chain parts of a robot file: ``branches``, ``actuated`` and
``platform_home`` (called by :func:`acdm.description.describe`).

Robot-file keys (all optional; docs/closed-chains.md)::

    expression: "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10"
    actuated: [D2, D5, D8]          # the driven joints; the other leg joints are passive
    branches:                       # per leg, keyed by its first instance
      R1: {base: {xyz: [0, 0, 0]}, platform: {xyz: [-40, -23, 0], rpy: [0, 0, 0]}}
      R4: {base: 3, platform: 2}    # or surface codes (base: of the module before the sum)
    platform_home: {xyz: [0, 0, 300], rpy: [0, 0, 0]}   # nominal platform pose

Joints outside the legs (the serial parts before and after the sum) are always
actuated; listing them under ``actuated`` is allowed. ``actuated`` may be left out
while a mechanism is being designed (mobility needs no actuation); forward and
inverse kinematics then say that it is missing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from acdm.algebra.ast import Expr, Kind
from acdm.algebra.structure import ClosedStructure, closed_structure
from acdm.errors import CatalogError, NotSupportedError, RobotFileError

if TYPE_CHECKING:
    from acdm.catalog.types import Pose
    from acdm.description.types import BranchAnchors, Instance

__all__ = ["check_closed_chain"]


def _catalog_surface(inst: Instance, code: int, where: tuple[str | int, ...], role: str,
                     path: str) -> None:
    if inst.module_type is None or inst.dh is not None:
        raise RobotFileError(
            f"{role} {inst.name} has no catalog geometry (it is given by 'dh'), so it has "
            "no surface codes; give an anchor pose {xyz: [...], rpy: [...]} instead",
            path=path, key_path=where)
    try:
        inst.module_type.surface(code)
    except CatalogError as exc:
        raise RobotFileError(exc.message, path=path, key_path=where) from None


def _check_branch(anchor: BranchAnchors, s: ClosedStructure, by_name: Mapping[str, Instance],
                  attach: Mapping[str, int], path: str) -> None:
    where: tuple[str | int, ...] = ("branches", anchor.name)
    if isinstance(anchor.base, int):
        if anchor.name in attach:
            raise RobotFileError(
                f"leg {anchor.name} gets its base surface twice ('attach' and "
                "'branches.base'); keep one", path=path, key_path=(*where, "base"))
        if not s.prefix:
            raise RobotFileError(
                f"leg {anchor.name} starts on the robot's base, which has no surface codes; "
                "give an anchor pose {xyz: [...], rpy: [...]} instead", path=path,
                key_path=(*where, "base"))
        carrier = by_name[s.prefix[-1].terms()[-1].name]
        _catalog_surface(carrier, anchor.base, (*where, "base"), "the module before the sum",
                         path)
    if isinstance(anchor.platform, int):
        platform = by_name[s.platform.name]
        if platform.kind is not Kind.L:
            raise RobotFileError(
                f"the platform {platform.name} is a joint, whose surfaces move with it; legs "
                "end on a platform surface only when the platform is a link (L); give an "
                "anchor pose {xyz: [...], rpy: [...]} in its frame instead", path=path,
                key_path=(*where, "platform"))
        _catalog_surface(platform, anchor.platform, (*where, "platform"), "the platform", path)


def check_closed_chain(expression: Expr, by_name: Mapping[str, Instance],
                       branches: Mapping[str, BranchAnchors], actuated: Sequence[str],
                       platform_home: Pose | None, attach: Mapping[str, int],
                       path: str) -> None:
    """Check the closed-chain keys of a robot file against its expression.

    Raises:
        RobotFileError: with the key path (``branches.R1.platform``, ``actuated.2``, …):
            closed-chain keys on a robot without a closed sum, a branch name that does not
            start a leg, a surface code on a module without catalog surfaces or that the
            module does not have, an actuated name that is not a joint or is repeated.
            Also closed-chain keys on an expression whose loops this version cannot
            model (e.g. two closed sums), at the key path ``expression``.
    """
    given = [key for key, value in (("branches", branches), ("actuated", actuated),
                                    ("platform_home", platform_home)) if value]
    if not given:
        return
    try:
        s = closed_structure(expression)
    except NotSupportedError as exc:
        raise RobotFileError(f"'{given[0]}' is given, but {exc}", path=path,
                             key_path=("expression",)) from None
    if s is None:
        raise RobotFileError(
            f"'{given[0]}' describes a closed chain, but '{expression}' closes no loops (a "
            "closed chain is a sum followed by its platform, B · (C1 + C2) · P); for a tree "
            "use 'attach'", path=path, key_path=(given[0],))
    legs = s.leg_names
    for name, anchor in branches.items():
        if name not in legs:
            raise RobotFileError(
                f"{name!r} does not start a leg of the closed sum; legs (by first instance): "
                f"{', '.join(legs)}", path=path, key_path=("branches", name))
        _check_branch(anchor, s, by_name, attach, path)
    seen: set[str] = set()
    for i, name in enumerate(actuated):
        inst = by_name.get(name)
        if inst is None or not inst.is_joint:
            joints = ", ".join(n for n, v in by_name.items() if v.is_joint)
            what = "not an instance" if inst is None else f"a link ({inst.kind.value})"
            raise RobotFileError(
                f"actuated {name!r} is {what}; actuated joints must be R or D instances: "
                f"{joints}", path=path, key_path=("actuated", i))
        if name in seen:
            raise RobotFileError(f"{name} is listed twice under 'actuated'", path=path,
                                 key_path=("actuated", i))
        seen.add(name)
