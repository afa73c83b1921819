"""Parallel mechanisms: ``k`` legs on a base and a platform, ``(C1 + … + Ck) · P · A``.

An inventory with a ``parallel:`` section (:mod:`acdm.design.parallel_spec`) asks for
them: every leg a chain of modules (``leg_modules`` of them, ``×`` groups of 2 or 3
rotary modules where ``cross`` allows: universal and spherical joints), all legs of one
candidate sharing the *pattern* (the kinds and ``×`` grouping, e.g. ``R · D · R`` or
``(R × R) · D · (R × R × R)``), each leg's actuated joint chosen by the ``actuated``
rule (``identical_legs``: all legs the same); the platform (a frame or a link module),
and an optional serial arm on it from the remaining stock. Leg ``i`` (the ``i``-th by
instance numbers, the printed expression sorts the legs) stands on base mount ``i`` and
ends on platform mount ``i``.

Duplicates removed by construction:

- legs are a *multiset*: identical legs permuted are one candidate;
- distinct legs on a regular arrangement (both circles at ``2πi/k + offset``) of a
  bare platform are listed once per cyclic class: the arrangement turned by ``2π/k``
  about the base z axis is the same mechanism turned as a whole (the least rotation of
  the slot sequence represents the class; explicit angle lists have no such symmetry,
  and neither has a platform carrying an arm, which does not turn with the legs);
- surfaces run over their symmetry classes (one code per class) as for serial chains.

``tests/design/test_parallel_families.py`` checks this stream against a brute force that
lists every ordered assembly with every surface and tells mechanisms apart by the legs'
and the arm's kinematic signatures and the arrangement's rotation.

>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type3": 6, "Linear150": 3}, "surfaces": [1],
...     "dof": 3, "parallel": {"legs": 3, "leg_modules": 3, "base_radius": 400,
...                            "platform_radius": 120}})
>>> [c.expression for c in enumerate_parallel(inv)][1]
'(R1_1 * D2_1 * R3_1 + R4_1 * D5_1 * R6_1 + R7_1 * D8_1 * R9_1) * L10'
>>> [c.actuated for c in enumerate_parallel(inv)][1], count_parallel(inv)
(('D2', 'D5', 'D8'), 3)
"""

from __future__ import annotations

import itertools
import json
from collections import Counter
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from acdm.algebra import Kind, Term, cross, parallel, serial, to_ascii
from acdm.design.inventory import Inventory
from acdm.design.keys import bound_text, split_key
from acdm.design.parallel_spec import Pose6
from acdm.design.trees import PartModules, _chains

__all__ = ["ParallelCandidate", "count_parallel", "enumerate_parallel", "parallel_from_key",
           "single_legs"]

Part = tuple[str, str, int]       # type, kind, surface
Group = tuple[Part, ...]          # one module, or a × group of rotary modules
Leg = tuple[Group, ...]
FRAME = "frame"                   # the type name of a kinematics-only platform


@dataclass(frozen=True)
class ParallelCandidate(PartModules):
    """A parallel mechanism (module docstring).

    Attributes:
        index: Position in the enumeration stream.
        legs: The legs, in slot order (leg ``i`` on mounts ``i``).
        platform: The platform's module type, or ``"frame"``.
        arm: The serial arm's modules on the platform (may be empty).
        base: Per leg, its base mount pose (xyz, rpy; base frame).
        top: Per leg, its end frame's pose in the platform frame.
        act: The actuated module's position within each leg (0-based).
        home: The robot's ``platform_home`` (robot-file data), or ``None``.
    """

    index: int
    legs: tuple[Leg, ...]
    platform: str
    arm: tuple[Part, ...]
    base: tuple[Pose6, ...]
    top: tuple[Pose6, ...]
    act: int
    home: Mapping[str, Any] | None = None

    @property
    def parts(self) -> tuple[Part, ...]:
        """Every module: legs in slot order, the platform (type ``"frame"`` for a
        frame), the arm."""
        flat = [p for leg in self.legs for g in leg for p in g]
        return (*flat, (self.platform, "L", 0), *self.arm)

    @property
    def modules(self) -> int:
        """Number of modules (a frame platform is none)."""
        return len(self.types) - (self.platform == FRAME)

    @property
    def dof(self) -> int:
        """Actuated joints: one per leg and the arm's."""
        return len(self.legs) + sum(1 for p in self.arm if p[1] != "L")

    @property
    def leg_size(self) -> int:
        """Modules per leg."""
        return sum(len(g) for g in self.legs[0])

    @property
    def heads(self) -> tuple[str, ...]:
        """The first instance of each leg."""
        return tuple(self.names[i * self.leg_size] for i in range(len(self.legs)))

    @property
    def actuated(self) -> tuple[str, ...]:
        """The actuated instances: each leg's, then the arm's joints."""
        n, names = self.leg_size, self.names
        arm0 = n * len(self.legs) + 1
        return (*(names[i * n + self.act] for i in range(len(self.legs))),
                *(names[arm0 + j] for j, p in enumerate(self.arm) if p[1] != "L"))

    @cached_property
    def expression(self) -> str:
        """The canonical expression (ASCII)."""
        k = 0

        def term(part: Part, surface: bool = True) -> Term:
            nonlocal k
            k += 1
            return Term(Kind(part[1]), k, part[2] if surface else None)

        branches = []
        for leg in self.legs:
            groups = [cross(*(term(p) for p in g)) for g in leg]
            branches.append(serial(*groups))
        plat = term((self.platform, "L", 0), surface=False)
        arm = [term(p) for p in self.arm]
        return to_ascii(serial(parallel(*branches), plat, *arm))

    @cached_property
    def key(self) -> str:
        """Expression, types and the mechanism's data (JSON): its identity."""
        bound = bound_text(self.names, self.types)
        data = {"legs": self.legs, "platform": self.platform, "arm": self.arm,
                "base": self.base, "top": self.top, "act": self.act, "home": self.home}
        return f"{self.expression} | {bound} | parallel {json.dumps(data, separators=(',', ':'))}"

    def robot_mapping(self, length_unit: str = "mm", *, tool: Mapping[str, Any] | None = None,
                      catalogs: tuple[str, ...] = (), name: str | None = None,
                      description: str = "") -> dict[str, Any]:
        """The robot file data (as :meth:`acdm.design.enumerate.Candidate.robot_mapping`):
        ``actuated``, ``branches`` (mount poses) and ``platform_home`` included."""
        def pose(p: Pose6) -> dict[str, list[float]]:
            return {"xyz": list(p[:3]), "rpy": list(p[3:])}

        branches = {h: {"base": pose(b), "platform": pose(t)}
                    for h, b, t in zip(self.heads, self.base, self.top, strict=True)}
        extra: dict[str, Any] = {"actuated": list(self.actuated), "branches": branches}
        if self.home is not None:
            extra["platform_home"] = dict(self.home)
        data = self._robot_data(length_unit, tool, catalogs, name, description, extra)
        if self.platform == FRAME:
            data["modules"][self.names[self.leg_size * len(self.legs)]] = {"dh": {}}
        return data


def parallel_from_key(key: str, index: int = -1) -> ParallelCandidate:
    """Rebuild a candidate from its :attr:`ParallelCandidate.key`."""
    data = json.loads(split_key(key)[2].removeprefix("parallel "))

    def tup(x: Any) -> Any:
        return tuple(tup(v) for v in x) if isinstance(x, list) else x

    return ParallelCandidate(index, tup(data["legs"]), data["platform"], tup(data["arm"]),
                             tup(data["base"]), tup(data["top"]), data["act"], data["home"])


def _act(leg: Leg, rule: str | int) -> int | None:
    """The actuated module's position in ``leg`` by ``rule``, or ``None``."""
    flat = [p for g in leg for p in g]
    joints = [i for i, p in enumerate(flat) if p[1] != "L"]
    if rule == "D":
        ds = [i for i in joints if flat[i][1] == "D"]
        return ds[0] if ds else None
    if rule == "first":
        return joints[0] if joints else None
    assert isinstance(rule, int)
    return joints[rule - 1] if len(joints) >= rule else None


def single_legs(inv: Inventory, left: list[int], *, prune: bool = True) -> list[Leg]:
    """Every leg the ``left`` counts allow (one leg), with ``leg_modules`` modules, ×
    groups where ``cross`` allows; surfaces over their classes with ``prune``."""
    spec = inv.parallel
    assert spec is not None
    sizes = (1, *spec.cross)
    out: list[Leg] = []
    leg: list[Group] = []

    def surfaces(s: int) -> tuple[int, ...]:
        item = inv.stock[s]
        return item.representatives if prune else item.surfaces

    def groups(size: int) -> Iterator[Group]:
        picked: list[Part] = []

        def fill(m: int) -> Iterator[Group]:
            if m == size:
                yield tuple(picked)
                return
            for s, item in enumerate(inv.stock):
                if left[s] == 0 or (size > 1 and item.kind != "R"):
                    continue
                left[s] -= 1
                for code in surfaces(s):
                    picked.append((item.type, item.kind, code))
                    yield from fill(m + 1)
                    picked.pop()
                left[s] += 1

        yield from fill(0)

    def visit(modules: int, n: int) -> None:
        if modules == n:
            out.append(tuple(leg))
            return
        for size in sizes:
            if modules + size > n:
                continue
            for g in list(groups(size)):
                use = Counter(inv.index(p[0]) for p in g)
                if any(left[s] < c for s, c in use.items()):
                    continue
                for s, c in use.items():
                    left[s] -= c
                leg.append(g)
                visit(modules + size, n)
                leg.pop()
                for s, c in use.items():
                    left[s] += c

    for n in range(spec.leg_modules[0], spec.leg_modules[1] + 1):
        visit(0, n)
    return sorted(set(out))


def _pattern(leg: Leg) -> tuple[tuple[str, ...], ...]:
    return tuple(tuple(p[1] for p in g) for g in leg)


def _use(inv: Inventory, legs: tuple[Leg, ...]) -> Counter[int]:
    return Counter(inv.index(p[0]) for leg in legs for g in leg for p in g)


def _multisets(inv: Inventory, legs: list[Leg], k: int, left: list[int],
               identical: bool = False) -> Iterator[tuple[int, ...]]:
    """Non-decreasing ``k``-tuples of indices into ``legs`` within the ``left`` counts
    (``identical``: only ``(i, i, …)``)."""
    need = [_use(inv, (leg,)) for leg in legs]
    if identical:
        for i in range(len(legs)):
            if all(left[s] >= k * c for s, c in need[i].items()):
                yield (i,) * k
        return
    picked: list[int] = []

    def choose(start: int) -> Iterator[tuple[int, ...]]:
        if len(picked) == k:
            yield tuple(picked)
            return
        for i in range(start, len(legs)):
            if any(left[s] < c for s, c in need[i].items()):
                continue
            for s, c in need[i].items():
                left[s] -= c
            picked.append(i)
            yield from choose(i)
            picked.pop()
            for s, c in need[i].items():
                left[s] += c

    yield from choose(0)


def arrangements(chosen: tuple[int, ...], cyclic: bool) -> list[tuple[int, ...]]:
    """The distinct orders of the multiset ``chosen`` on the slots; with ``cyclic``, one
    per class of cyclic shifts (the least rotation).

    >>> arrangements((0, 0, 1, 2), cyclic=True)
    [(0, 0, 1, 2), (0, 0, 2, 1), (0, 1, 0, 2)]
    >>> len(arrangements((0, 0, 1, 2), cyclic=False))
    12
    """
    out = sorted(set(itertools.permutations(chosen)))
    if cyclic:
        out = [p for p in out if p == min(p[i:] + p[:i] for i in range(len(p)))]
    return out


def enumerate_parallel(inv: Inventory, *, prune: bool = True,
                       dedup: bool = True) -> Iterator[ParallelCandidate]:
    """Every parallel mechanism of the inventory (module docstring), one at a time: by
    leg count, leg pattern, the multiset of legs, its arrangements, then the arms.
    ``prune=False``: every allowed surface; ``dedup=False``: every ordered assembly
    (the brute force the tests compare with)."""
    spec = inv.parallel
    assert spec is not None
    lo, hi = inv.dof
    counts = [s.count for s in inv.stock]
    if spec.platform is not None:
        counts[inv.index(spec.platform)] -= 1
        if counts[inv.index(spec.platform)] < 0:
            return
    platform = spec.platform or FRAME
    index = 0
    for k in spec.legs:
        base, top = spec.mounts(k)
        legs = single_legs(inv, counts, prune=prune)
        by_pattern: dict[tuple[Any, ...], list[Leg]] = {}
        for leg in legs:
            act = _act(leg, spec.actuated)
            if act is not None:
                by_pattern.setdefault((_pattern(leg), act), []).append(leg)
        for (_, act), members in by_pattern.items():
            for chosen in _multisets(inv, members, k, list(counts), spec.identical_legs):
                # an arm is fixed to the platform: turning the legs' arrangement under it
                # makes another mechanism, so only bare platforms merge cyclic shifts
                cyclic = arrangements(chosen, dedup and spec.regular(k))
                every = arrangements(chosen, False)
                left = list(counts)
                for s, c in _use(inv, tuple(members[i] for i in chosen)).items():
                    left[s] -= c
                for arm in _arms(inv, left, spec.arm_modules, prune):
                    parts = [(inv.stock[s].type, inv.stock[s].kind, c) for s, c in arm]
                    dof = k + sum(1 for p in parts if p[1] != "L")
                    n = k * sum(len(g) for g in members[0]) + len(parts) + (
                        spec.platform is not None)
                    if not (lo <= dof <= hi and inv.modules[0] <= n <= inv.modules[1]):
                        continue
                    for order in every if parts else cyclic:
                        yield ParallelCandidate(index, tuple(members[i] for i in order),
                                                platform, tuple(parts), base, top, act,
                                                spec.home)
                        index += 1


def _arms(inv: Inventory, left: list[int], lengths: tuple[int, int], prune: bool
          ) -> Iterator[tuple[tuple[int, int], ...]]:
    if lengths[0] == 0:
        yield ()
    if lengths[1] >= 1:
        yield from _chains(inv, left, (max(1, lengths[0]), lengths[1]), arm=True, prune=prune)


def count_parallel(inv: Inventory, *, prune: bool = True) -> int:
    """How many candidates :func:`enumerate_parallel` yields (by enumerating them);
    ``prune=False``: every ordered assembly with every surface (no merging at all)."""
    return sum(1 for _ in enumerate_parallel(inv, prune=prune, dedup=prune))
