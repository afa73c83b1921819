"""Trees: several arms on a common trunk, ``B · (C1 + … + Ck)``.

An inventory with ``arms: k`` (k ≥ 2) asks for trees: a trunk of modules, then ``k``
arms, each mounted on a surface of the trunk's last module (the robot file's
``attach``). ``dof`` and ``module_count`` count the whole tree; ``trunk`` (``{min,
max}`` or a number) bounds the trunk's module count, ``arm_modules`` each arm's; the
last module of every arm carries a tool (its default surface unless ``tool_surface:
any``).

Duplicates. ``+`` is commutative, so arms are listed as a set: in increasing order of
``(attach surface, modules, surfaces)``, which removes the permutations of identical
arms; two arms never share a surface. Within the trunk and the arms, surfaces run over
their symmetry classes as for serial chains. What remains alike — arms turned together
by a full-turn joint of the trunk, links along an axis — is merged by the tree's
kinematic signature (:func:`tree_signature`: the serial signature's features over the
whole tree, arms in every order, the least).

>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type1": 1, "Type3": 2}, "dof": 3, "arms": 2,
...                       "surfaces": [1, 2, 3]})
>>> first = next(iter(enumerate_trees(inv)))
>>> first.expression, first.attach
('R1 * (R2_1 + R3_1)', (1, 2))
"""

from __future__ import annotations

import itertools
from collections import Counter
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from acdm.algebra import Kind, Term, parallel, serial, to_ascii
from acdm.design.enumerate import Modules
from acdm.design.inventory import Inventory
from acdm.design.keys import bound_text, split_key
from acdm.kinematics.chain import fk_all
from acdm.reconfig.signature import ChainFeatures, features_signature

__all__ = ["PartModules", "TreeCandidate", "enumerate_trees", "tree_features",
           "tree_signature"]

Part = tuple[str, str, int]  # type, kind, surface


class PartModules(Modules):
    """Candidates listed as ``(type, kind, surface)`` parts (trees, parallel
    mechanisms): their types and kinds follow from :attr:`parts`."""

    @property
    def parts(self) -> tuple[Part, ...]:
        """Every module, in instance order."""
        raise NotImplementedError

    @property
    def types(self) -> tuple[str, ...]:
        """Module types, in :attr:`parts` order."""
        return tuple(p[0] for p in self.parts)

    @property
    def kinds(self) -> tuple[str, ...]:
        """Kinds, in :attr:`parts` order."""
        return tuple(p[1] for p in self.parts)


@dataclass(frozen=True)
class TreeCandidate(PartModules):
    """A tree: trunk modules, then arms on the trunk's last module.

    Attributes:
        index: Position in the enumeration stream.
        trunk: ``(type, kind, surface)`` per trunk module (the last one's surface is
            unused: the arms' attach surfaces replace it).
        arms: Per arm, its modules.
        attach: Per arm, the surface of the trunk's last module it is mounted on.
    """

    index: int
    trunk: tuple[Part, ...]
    arms: tuple[tuple[Part, ...], ...]
    attach: tuple[int, ...]

    @property
    def parts(self) -> tuple[Part, ...]:
        """Every module, trunk first, then arm by arm."""
        return (*self.trunk, *(p for arm in self.arms for p in arm))

    def _terms(self) -> tuple[list[Term], list[list[Term]]]:
        names, k = self.names, 0
        trunk = []
        for i, (_, kind, code) in enumerate(self.trunk):
            last = i == len(self.trunk) - 1
            trunk.append(Term(Kind(kind), k + 1, None if last else code))
            k += 1
        arms = []
        for arm in self.arms:
            terms = []
            for _, kind, code in arm:
                terms.append(Term(Kind(kind), k + 1, code))
                k += 1
            arms.append(terms)
        del names
        return trunk, arms

    @cached_property
    def expression(self) -> str:
        """The canonical expression (ASCII)."""
        trunk, arms = self._terms()
        return to_ascii(serial(*trunk, parallel(*(serial(*a) for a in arms))))

    @property
    def arm_heads(self) -> tuple[str, ...]:
        """The first instance of each arm."""
        out, k = [], len(self.trunk)
        for arm in self.arms:
            out.append(self.names[k])
            k += len(arm)
        return tuple(out)

    @property
    def arm_tips(self) -> tuple[str, ...]:
        """The last instance of each arm (its end effector's name)."""
        out, k = [], len(self.trunk)
        for arm in self.arms:
            k += len(arm)
            out.append(self.names[k - 1])
        return tuple(out)

    @cached_property
    def key(self) -> str:
        """Expression, types and attach surfaces: the candidate's identity."""
        bound = bound_text(self.names, self.types)
        attach = " ".join(f"{h}={c}" for h, c in zip(self.arm_heads, self.attach, strict=True))
        return f"{self.expression} | {bound} | attach {attach}"

    def robot_mapping(self, length_unit: str = "mm", *, tool: Mapping[str, Any] | None = None,
                      catalogs: tuple[str, ...] = (), name: str | None = None,
                      description: str = "") -> dict[str, Any]:
        """The robot file data (as :meth:`acdm.design.enumerate.Candidate.robot_mapping`);
        the tool pose applies to every arm."""
        return self._robot_data(length_unit, tool, catalogs, name, description,
                                {"attach": dict(zip(self.arm_heads, self.attach, strict=True))})


def tree_from_key(key: str, index: int = -1) -> TreeCandidate:
    """Rebuild a tree from its :attr:`TreeCandidate.key`."""
    from acdm.algebra import parse
    from acdm.algebra.ast import Parallel, Serial

    expression, bound, attach = split_key(key)
    types = dict(bound)
    codes = {h: int(c) for h, c in (item.split("=") for item in attach.split()[1:])}
    expr = parse(expression)
    assert isinstance(expr, Serial) and isinstance(expr.items[-1], Parallel)

    def part(t: Term) -> Part:
        return (types[t.name], t.kind.value, t.surface if t.surface is not None else 1)

    trunk = tuple(part(t) for item in expr.items[:-1] for t in item.terms())
    arms = [tuple(part(t) for t in branch.terms()) for branch in expr.items[-1].items]
    heads = [branch.terms()[0].name for branch in expr.items[-1].items]
    order = sorted(range(len(arms)), key=lambda i: int(heads[i][1:]))
    return TreeCandidate(index, trunk, tuple(arms[i] for i in order),
                         tuple(codes[heads[i]] for i in order))


def _range(value: tuple[int, int] | None, default: tuple[int, int]) -> tuple[int, int]:
    return default if value is None else value


def _chains(inv: Inventory, left: list[int], lengths: tuple[int, int], *, arm: bool,
            first: int | None = None, prune: bool = True
            ) -> Iterator[tuple[tuple[int, int], ...]]:
    """Chains ``((stock, surface), …)`` of the given lengths within the ``left`` counts.
    An arm's last module sits on its tool surface; a trunk's last module keeps its
    default one (the arms' attach surfaces replace it); ``first`` fixes the first
    module's stock (and the inventory's base surface applies to a trunk)."""
    chain: list[tuple[int, int]] = []

    def visit(p: int, n: int) -> Iterator[tuple[tuple[int, int], ...]]:
        if p == n:
            yield tuple(chain)
            return
        for s in (first,) if p == 0 and first is not None else range(len(inv.stock)):
            if left[s] == 0:
                continue
            item = inv.stock[s]
            free = item.representatives if prune else item.surfaces
            if p == n - 1:
                codes = free if arm and inv.tool_surface == "any" else (item.default_surface,)
            elif p == 0 and not arm and inv.base is not None and inv.base[1] is not None:
                codes = (inv.base[1],)
            else:
                codes = free
            left[s] -= 1
            for code in codes:
                chain.append((s, code))
                yield from visit(p + 1, n)
                chain.pop()
            left[s] += 1

    for n in range(lengths[0], lengths[1] + 1):
        yield from visit(0, n)


def enumerate_trees(inv: Inventory, *, prune: bool = True) -> Iterator[TreeCandidate]:
    """Every tree of the inventory (module docstring), one at a time: trunks by length,
    then sets of arms (in increasing ``(attach surface, arm)`` order) within the counts,
    the module budget and the degrees of freedom; ``prune=False``: every allowed surface
    instead of one per symmetry class."""
    k = inv.arms
    lo, hi = inv.dof
    index = 0
    trunk_len = _range(inv.trunk_modules, (1, max(1, inv.modules[1] - k)))
    arm_len = _range(inv.arm_modules, (1, inv.modules[1]))
    base = inv.base[0] if inv.base is not None else None

    def parts(chain: tuple[tuple[int, int], ...]) -> tuple[Part, ...]:
        return tuple((inv.stock[s].type, inv.stock[s].kind, c) for s, c in chain)

    def joints(chain: tuple[tuple[int, int], ...]) -> int:
        return sum(1 for s, _ in chain if inv.stock[s].is_joint)

    for trunk in _chains(inv, [s.count for s in inv.stock], trunk_len, arm=False, first=base,
                         prune=prune):
        left = [s.count for s in inv.stock]
        for s, _ in trunk:
            left[s] -= 1
        budget = inv.modules[1] - len(trunk)
        top = min(arm_len[1], budget - (k - 1) * arm_len[0])
        arms = [a for a in _chains(inv, left, (arm_len[0], top), arm=True, prune=prune)] \
            if top >= arm_len[0] else []
        pairs = [(code, a) for code in inv.stock[trunk[-1][0]].surfaces for a in arms]
        for picked in _arm_sets(pairs, k, left, budget):
            used = len(trunk) + sum(len(arm) for _, arm in picked)
            dof = joints(trunk) + sum(joints(arm) for _, arm in picked)
            if lo <= dof <= hi and inv.modules[0] <= used:
                yield TreeCandidate(index, parts(trunk), tuple(parts(a) for _, a in picked),
                                    tuple(c for c, _ in picked))
                index += 1


Chain = tuple[tuple[int, int], ...]


def _arm_sets(pairs: list[tuple[int, Chain]], k: int, left: list[int], budget: int
              ) -> Iterator[tuple[tuple[int, Chain], ...]]:
    """Sets of ``k`` (attach surface, arm) pairs from ``pairs`` (sorted by surface), in
    increasing order, on distinct surfaces, within the ``left`` counts and ``budget``
    modules."""
    picked: list[tuple[int, Chain]] = []

    def choose(start: int, modules: int) -> Iterator[tuple[tuple[int, Chain], ...]]:
        if len(picked) == k:
            yield tuple(picked)
            return
        for i in range(start, len(pairs)):
            code, arm = pairs[i]
            need = Counter(s for s, _ in arm)
            if (picked and code == picked[-1][0]) or modules + len(arm) > budget \
                    or any(n > left[s] for s, n in need.items()):
                continue
            for s, n in need.items():
                left[s] -= n
            picked.append(pairs[i])
            yield from choose(i + 1, modules + len(arm))
            picked.pop()
            for s, n in need.items():
                left[s] += n

    yield from choose(0, 0)


def tree_features(robot: Any, order: tuple[int, ...]) -> ChainFeatures:
    """The features of a tree robot for the signature, arms in ``order`` (indices of
    ``robot.model.branches``): the trunk's frames once, then each arm's, every joint
    turning only the frames of its own subtree."""
    model, bm = robot.model, robot.bodies
    metres = bm.metres
    branches = model.branches
    trunk = 0
    first = branches[0].segments
    while all(len(b.segments) > trunk and b.segments[trunk] == first[trunk] for b in branches):
        trunk += 1
    chains = [fk_all(model.chain(b), np.zeros(model.chain(b).dof)) for b in range(len(branches))]
    # frame numbers of each branch chain's frames in the flat list
    shared = len(model.base) + sum(len(model.segments[i].steps) for i in first[:trunk])
    frames = list(chains[order[0]][:shared + 1])
    where: dict[tuple[int, int], int] = {}
    for b in range(len(branches)):
        for f in range(shared + 1):
            where[(b, f)] = f
    blocks = []
    for b in order:
        start = len(frames)
        for f in range(shared + 1, len(chains[b])):
            where[(b, f)] = len(frames)
            frames.append(chains[b][f])
        blocks.append((start, len(frames)))
    end_of = {b: blocks[order.index(b)][1] for b in order}
    joints, ends = [], []
    for jp, lim in zip(bm.joints, robot.limits, strict=True):
        f = where[(jp.branch, jp.frame)]
        joints.append((f, jp.kind, np.array(jp.axis), np.array(jp.point) / metres,
                       float(lim.lower), float(lim.upper), lim.rated_effort, lim.peak_effort))
        ends.append(len(frames) if jp.frame <= shared else end_of[jp.branch])
    bodies = tuple((where[(b.branch, b.frame)], b.mass, np.array(b.com) / metres)
                   for b in bm.bodies)
    junctions = []
    for b in order:
        offset = len(model.base)
        for i in branches[b].segments:
            offset += len(model.segments[i].steps)
            if where[(b, offset)] not in junctions:
                junctions.append(where[(b, offset)])
    tools = tuple(blocks[k][1] - 1 for k in range(len(order)))
    rank = sorted(range(len(joints)), key=lambda i: joints[i][0])  # joints in frame order
    return ChainFeatures(robot.description.units.length, len(robot.description.instances),
                         np.array(frames), tuple(joints[i] for i in rank), bodies,
                         tuple(junctions), joint_ends=tuple(ends[i] for i in rank), tools=tools)


def tree_signature(robot: Any) -> str:
    """The least of the signatures of the tree's features over every order of its arms
    (equal for trees that are the same mechanism, arms matched in any order)."""
    n = len(robot.model.branches)
    return min(features_signature(tree_features(robot, order))
               for order in itertools.permutations(range(n)))
