"""Is a state of a build plan physically valid? Mounts, bench pieces, rest collisions.

A state of a plan is everything on the robot (what stands on the base) and on the
bench (the pieces set aside). It is physically valid when

- **every mount holds one module at a time**: a mount is a surface of a module, a
  module's only output (an explicit D-H module), the robot's base, or an anchor pose
  on the base or on a module (:func:`overfull` lists the mounts that hold more); and
- the robot and every bench piece of two or more modules is a robot the algebra can
  write (a piece stands on its first module).

At the **rest pose** — every joint at zero, ``q = 0`` — the robot and every bench
piece is checked for self-collision with acdm's collision checker
(:mod:`acdm.collision`, the adjacent rule, as ``acdm check --collisions`` does):
:func:`rest_check`. Closed chains are not checked for collisions (their rest pose is
an assembly problem of its own); the check says so.

>>> import acdm
>>> from acdm.reconfig.assembly import assembly_of
>>> overfull(assembly_of(acdm.load("examples/arm-6dof.yaml").description))
()
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from acdm.catalog.types import Pose
from acdm.description import RobotDescription
from acdm.errors import AcdmError
from acdm.reconfig.assembly import Assembly, Join, Module
from acdm.reconfig.check import check_description
from acdm.reconfig.rebuild import describe_assembly

__all__ = ["REST", "RestCheck", "bench_pieces", "mount", "overfull", "rest_check"]

#: The rest pose at which every intermediate robot is checked for self-collision: every
#: joint at zero.
REST = "q = 0"


def mount(j: Join) -> tuple[str | None, Hashable]:
    """The mount a join occupies: its parent and the place on it (code, pose or its only
    output); a leg's end carries its platform on its own output too."""
    at: Hashable = j.at
    if isinstance(j.at, Pose):
        at = ("pose", tuple(float(v) for v in j.at.xyz), tuple(float(v) for v in j.at.rpy))
    return (j.parent, at)


def overfull(a: Assembly | Sequence[Join]) -> tuple[tuple[str | None, Hashable], ...]:
    """The mounts of ``a`` that hold more than one module (module docstring)."""
    joins = a.joins if isinstance(a, Assembly) else tuple(a)
    seen: dict[tuple[str | None, Hashable], int] = {}
    for j in joins:
        seen[mount(j)] = seen.get(mount(j), 0) + 1
    return tuple(m for m, n in seen.items() if n > 1)


@dataclass(frozen=True)
class RestCheck:
    """The self-collision check of one robot or bench piece at :data:`REST`.

    Attributes:
        where: ``robot`` or ``bench: R1 · R2`` (the piece's modules).
        checked: Whether it was checked (``False``: a closed chain, or a piece the
            algebra cannot write; :attr:`reason` says which).
        pairs: The colliding shape pairs (``R3:head``, ``R1:head``).
        reason: Why it was not checked, or ``""``.
    """

    where: str
    checked: bool
    pairs: tuple[tuple[str, str], ...] = ()
    reason: str = ""

    @property
    def colliding(self) -> bool:
        """Whether any checked pair collides at rest."""
        return bool(self.pairs)


def rest_check(description: RobotDescription, where: str = "robot") -> RestCheck:
    """Self-collision of ``description`` at :data:`REST` (module docstring)."""
    from acdm.algebra.structure import closes_loops

    if closes_loops(description.expression):
        return RestCheck(where, False, reason="a closed chain (not checked for collisions)")
    from acdm.collision.model import collision_model
    from acdm.kinematics.model import build_model

    cm = collision_model(description, build_model(description), ())
    hits = cm.pair_collisions(np.zeros((1, cm.dof)))[0]
    return RestCheck(where, True, tuple(pair for pair, hit in zip(cm.pair_names, hits,
                                                                  strict=True) if hit))


def bench_pieces(modules: Mapping[str, Module], joins: Sequence[Join], on_robot: set[str],
                 template: Assembly) -> list[tuple[tuple[str, ...], RobotDescription | None]]:
    """Every piece of two or more modules set aside on the bench: its modules (in module
    order) and its description standing on its first module (``None`` when the algebra
    cannot write it, e.g. a leg hanging from a platform)."""
    rest = [n for n in modules if n not in on_robot]
    out: list[tuple[tuple[str, ...], RobotDescription | None]] = []
    done: set[str] = set()
    for start in rest:
        if start in done:
            continue
        comp = {start}
        frontier = [start]
        while frontier:
            n = frontier.pop()
            for j in joins:
                for a, b in ((j.parent, j.child), (j.child, j.parent)):
                    if a == n and b is not None and b not in comp:
                        comp.add(b)
                        frontier.append(b)
        done |= comp
        names = tuple(n for n in modules if n in comp)
        if len(names) < 2:
            continue
        inner = tuple(j for j in joins if j.child in comp and j.parent in comp)
        roots = [n for n in names if not any(j.child == n for j in inner)]
        description = None
        if len(roots) == 1:
            piece = Assembly(
                name=f"{template.name}-bench", modules=tuple(modules[n] for n in names),
                joins=(Join(None, roots[0], None), *inner), units=template.units,
                catalog=template.catalog)
            try:
                description = check_description(describe_assembly(piece))
            except AcdmError:
                description = None
        out.append((names, description))
    return out
