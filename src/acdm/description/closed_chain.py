"""Checks of the closed-chain parts of a robot file: ``branches``, ``actuated`` and
``platform_home`` (called by :func:`acdm.description.describe`).

Robot-file keys (all optional; docs/closed-chains.md)::

    expression: "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10"
    actuated: [D2, D5, D8]          # the driven joints; the other leg joints are passive
    branches:                       # per leg, keyed by its name (its first instance)
      R1: {base: {xyz: [0, 0, 0]}, platform: {xyz: [-40, -23, 0], rpy: [0, 0, 0]}}
      R4: {base: 3, platform: 2}    # or surface codes (base: of the module before the sum)
    platform_home: {xyz: [0, 0, 300], rpy: [0, 0, 0]}   # nominal pose of the main platform
    # or, with several closed sums, per platform:
    # platform_home: {L10: {xyz: [...]}, L20: {xyz: [...]}}

Every closed sum (in series, inside a leg, inside a tree's branch) has legs; ``branches``
keys any of them by its name (:func:`acdm.algebra.structure.branch_name`): ``base`` is
where the leg mounts on the module before its sum, ``platform`` where its end meets
the platform of its sum (for a leg that ends in a sum, the branches of that sum carry
the ``platform`` anchors). Joints outside every leg (serial parts) are always actuated;
listing them under ``actuated`` is allowed. ``actuated`` may be left out while a
mechanism is being designed (mobility needs no actuation); forward and inverse
kinematics then say that it is missing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

from acdm.algebra.ast import Expr, Kind
from acdm.algebra.structure import LoopStructure, loop_structure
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


def _check_branch(anchor: BranchAnchors, s: LoopStructure, by_name: Mapping[str, Instance],
                  attach: Mapping[str, int], path: str) -> None:
    where: tuple[str | int, ...] = ("branches", anchor.name)
    mounts = dict(s.mounts)
    if anchor.base is not None and anchor.name not in mounts:
        raise RobotFileError(
            f"leg {anchor.name} starts with a sum, so it does not mount on anything itself; "
            "give the base anchors of that sum's legs", path=path, key_path=(*where, "base"))
    if isinstance(anchor.base, int):
        if anchor.name in attach:
            raise RobotFileError(
                f"leg {anchor.name} gets its base surface twice ('attach' and "
                "'branches.base'); keep one", path=path, key_path=(*where, "base"))
        carrier = mounts[anchor.name]
        if carrier is None:
            raise RobotFileError(
                f"leg {anchor.name} starts on the robot's base, which has no surface codes; "
                "give an anchor pose {xyz: [...], rpy: [...]} instead", path=path,
                key_path=(*where, "base"))
        _catalog_surface(by_name[carrier], anchor.base, (*where, "base"),
                         "the module before the sum", path)
    if anchor.platform is None:
        return
    end = next((e for e in s.closing if e.branch == anchor.name), None)
    if end is None:
        raise RobotFileError(
            f"leg {anchor.name} does not end on a platform itself (it ends in a sum); give "
            "the platform anchors of that sum's legs", path=path,
            key_path=(*where, "platform"))
    if isinstance(anchor.platform, int):
        assert end.platform is not None
        platform = by_name[end.platform]
        if platform.kind is not Kind.L:
            raise RobotFileError(
                f"the platform {platform.name} is a joint, whose surfaces move with it; legs "
                "end on a platform surface only when the platform is a link (L); give an "
                "anchor pose {xyz: [...], rpy: [...]} in its frame instead", path=path,
                key_path=(*where, "platform"))
        _catalog_surface(platform, anchor.platform, (*where, "platform"), "the platform", path)


def _check_actuated(actuated: Sequence[str], by_name: Mapping[str, Instance], path: str) -> None:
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


def check_closed_chain(expression: Expr, by_name: Mapping[str, Instance],
                       branches: Mapping[str, BranchAnchors], actuated: Sequence[str],
                       platform_home: Pose | None, attach: Mapping[str, int],
                       path: str, homes: Mapping[str, Pose] | None = None) -> None:
    """Check the closed-chain keys of a robot file against its expression.

    Raises:
        RobotFileError: with the key path (``branches.R1.platform``, ``actuated.2``, …):
            closed-chain keys on a robot without a closed sum, a branch name that does not
            name a leg, a surface code on a module without catalog surfaces or that the
            module does not have, an actuated name that is not a joint or is repeated, a
            platform home for a module that is no platform. Also closed-chain keys on an
            expression whose loops cannot be modelled (a sum directly followed by a
            sum), at the key path ``expression``.
    """
    named = dict(homes or {})
    given = [key for key, value in (("branches", branches), ("actuated", actuated),
                                    ("platform_home", platform_home or named)) if value]
    if not given:
        return
    try:
        s = loop_structure(expression)
    except NotSupportedError as exc:
        raise RobotFileError(f"'{given[0]}' is given, but {exc}", path=path,
                             key_path=("expression",)) from None
    if s is None:
        raise RobotFileError(
            f"'{given[0]}' describes a closed chain, but '{expression}' closes no loops (a "
            "closed chain is a sum followed by its platform, B · (C1 + C2) · P); for a tree "
            "use 'attach'", path=path, key_path=(given[0],))
    legs = [n for m in s.sums for n in m.leg_names]
    legs += [n for n, _ in s.mounts if n not in legs]
    for name, anchor in branches.items():
        if name not in legs:
            raise RobotFileError(
                f"{name!r} does not start a leg of a closed sum; legs (by first instance): "
                f"{', '.join(legs)}", path=path, key_path=("branches", name))
        _check_branch(anchor, s, by_name, attach, path)
    _check_actuated(actuated, by_name, path)
    for name in named:
        if name not in s.platforms:
            raise RobotFileError(
                f"platform_home names {name!r}, which is not a platform; platforms (the "
                f"module after each closed sum): {', '.join(s.platforms)}", path=path,
                key_path=("platform_home", name))
