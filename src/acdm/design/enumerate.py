"""Stream the serial configurations an inventory allows, as ACDM expressions.

A candidate is a sequence of modules ``(type, output surface)`` from the base to the
tool. Its instances are numbered 1, 2, … along the chain (``R1_2 · R2_4 · L3_1 · R4_1``),
every surface code is written out, so each sequence has exactly one canonical
expression (:attr:`Candidate.expression`, printed by :mod:`acdm.algebra`) and the
stream never holds the same expression twice. Nothing is materialised: candidates
come one at a time, by module count, then in inventory order.

With ``prune=True`` (the default) each module's surface runs over the representatives
of its symmetry classes only (:attr:`acdm.design.inventory.Stock.classes`); the
kinematic signature (:mod:`acdm.design.signature`) then removes what remains alike.

>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type2": 1, "Type3": 1}, "dof": 2,
...                       "surfaces": [1, 2]})
>>> [c.expression for c in enumerate_candidates(inv)][:3]
['R1_1 * R2_1', 'R1_2 * R2_1', 'R1_1 * R2_1']
>>> [c.key for c in enumerate_candidates(inv)][2]
'R1_1 * R2_1 | R1=Type3 R2=Type2'
>>> count_space(inv, prune=False), count_space(inv)
(4, 4)
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from functools import cache, cached_property
from typing import TYPE_CHECKING, Any

from acdm.algebra import Kind, Term, serial, to_ascii
from acdm.catalog.parts import Connector
from acdm.design.fit import dof_feasible, fits_after
from acdm.design.inventory import Inventory
from acdm.design.keys import bound_text, split_key

__all__ = ["Candidate", "Modules", "candidate_dof", "candidate_from_key", "count_space",
           "enumerate_candidates", "surface_choices"]


class Modules:
    """What serial chains and trees share: instances named by kind and position, and
    their robot file data. Subclasses give ``index``, ``types``, ``kinds`` and
    ``expression``."""

    if TYPE_CHECKING:  # given by the subclasses (dataclass fields or properties)
        index: int

        @property
        def types(self) -> tuple[str, ...]: ...

        @property
        def kinds(self) -> tuple[str, ...]: ...

        @property
        def expression(self) -> str: ...

    @property
    def names(self) -> tuple[str, ...]:
        """Instance names ``R1``, ``R2``, ``L3``, … (kind and position)."""
        return tuple(f"{k}{i + 1}" for i, k in enumerate(self.kinds))

    @property
    def dof(self) -> int:
        """Number of joints (of R, D and L modules; a candidate with ``N`` modules needs
        its inventory: :func:`candidate_dof`).

        Raises:
            ValueError: The candidate has a module of several joints (``N``).
        """
        if "N" in self.kinds:
            raise ValueError("the number of joints of an N module is in its type: use "
                             "candidate_dof(inventory, candidate)")
        return sum(1 for k in self.kinds if k != "L")

    @property
    def modules(self) -> int:
        """Number of modules."""
        return len(self.types)

    def _robot_data(self, length_unit: str, tool: Mapping[str, Any] | None,
                    catalogs: tuple[str, ...], name: str | None, description: str,
                    extra: Mapping[str, Any]) -> dict[str, Any]:
        data: dict[str, Any] = {"name": name or f"candidate-{self.index}"}
        if description:
            data["description"] = description
        data["units"] = {"length": length_unit}
        if catalogs:
            data["catalogs"] = list(catalogs)
        data["expression"] = self.expression
        data.update(extra)
        data["modules"] = {n: {"type": t} for n, t in zip(self.names, self.types, strict=True)}
        if tool is not None:
            data["tool"] = {"xyz": list(tool["xyz"]), "rpy": list(tool["rpy"])}
        return data


@dataclass(frozen=True)
class Candidate(Modules):
    """One configuration: modules from the base to the tool.

    Attributes:
        index: Position in the enumeration stream (deterministic for an inventory).
        types: Module type of each instance, base first.
        kinds: ``"R"``, ``"D"`` or ``"L"`` of each instance.
        surfaces: Output surface code of each instance (the last one carries the tool).
    """

    index: int
    types: tuple[str, ...]
    kinds: tuple[str, ...]
    surfaces: tuple[int, ...]


    @cached_property
    def expression(self) -> str:
        """The canonical expression (ASCII), e.g. ``R1_2 * R2_4 * L3_1``."""
        terms = [Term(Kind(k), i + 1, s)
                 for i, (k, s) in enumerate(zip(self.kinds, self.surfaces, strict=True))]
        return to_ascii(serial(*terms))

    @cached_property
    def key(self) -> str:
        """The expression plus the module types: the candidate's identity."""
        return f"{self.expression} | {bound_text(self.names, self.types)}"


    def robot_mapping(self, length_unit: str = "mm", *, tool: Mapping[str, Any] | None = None,
                      catalogs: tuple[str, ...] = (), name: str | None = None,
                      description: str = "") -> dict[str, Any]:
        """The robot file data of this candidate (for :func:`acdm.io.robot_file.load_description`).

        Args:
            length_unit: The robot's length unit.
            tool: The tool pose on the last module (``{"xyz": [...], "rpy": [...]}``).
            catalogs: Paths of the user catalog files, as the robot file should name them.
            name: The robot's name (default ``candidate-<index>``).
            description: The robot's description text.
        """
        return self._robot_data(length_unit, tool, catalogs, name, description, {})


def candidate_dof(inv: Inventory, candidate: Modules) -> int:
    """The number of joints of ``candidate``'s modules (``N`` types count theirs)."""
    return sum(inv.stock[inv.index(t)].dof for t in candidate.types)


def candidate_from_key(key: str, index: int = -1) -> Candidate:
    """Rebuild a candidate from its :attr:`Candidate.key` (serial keys only).

    >>> candidate_from_key("R1_2 * L2_1 | R1=Type1 L2=Link100").surfaces
    (2, 1)
    """
    expression, bound, _ = split_key(key)
    terms = [t.strip() for t in expression.split("*")]
    types = tuple(t for _, t in bound)
    kinds = tuple(t[0] for t in terms)
    surfaces = tuple(int(t.split("_", 1)[1]) for t in terms)
    if len(types) != len(terms):
        raise ValueError(f"not a candidate key: {key!r}")
    out = Candidate(index, types, kinds, surfaces)
    if key == f"{' * '.join(terms)} | {bound_text(out.names, types)}":  # as the key writes it
        out.__dict__.update(key=key, expression=expression)
    return out


def surface_choices(inv: Inventory, stock: int, position: int, length: int, prune: bool = True
                    ) -> tuple[int, ...]:
    """Surface codes of module ``stock`` at ``position`` of a chain of ``length`` (one
    per symmetry class with ``prune``)."""
    item = inv.stock[stock]
    if position == 0 and inv.base is not None and inv.base[1] is not None:
        return (inv.base[1],)
    if position == length - 1 and inv.tool_surface == "default":
        return (item.default_surface,)
    return item.representatives if prune else item.surfaces


def _allowed(inv: Inventory, position: int, out: Connector | None
             ) -> Iterator[int]:
    """Inventory modules that may stand at ``position`` after connector ``out``."""
    if position == 0 and inv.base is not None:
        yield inv.base[0]
        return
    for s in range(len(inv.stock)):
        if fits_after(inv, out, s):
            yield s


def _walk(inv: Inventory, length: int, prune: bool) -> Iterator[tuple[tuple[int, int], ...]]:
    """Depth-first over the chains of ``length`` modules: ``((stock, surface), …)``."""
    left = [s.count for s in inv.stock]
    chain: list[tuple[int, int]] = []

    def visit(position: int, dof: int, out: Connector | None
              ) -> Iterator[tuple[tuple[int, int], ...]]:
        if position == length:
            yield tuple(chain)
            return
        for s in _allowed(inv, position, out):
            if left[s] == 0:
                continue
            left[s] -= 1
            d = dof + inv.stock[s].dof
            if dof_feasible(inv, tuple(left), d, length - position - 1):
                for code in surface_choices(inv, s, position, length, prune):
                    chain.append((s, code))
                    yield from visit(position + 1, d, inv.stock[s].output(code))
                    chain.pop()
            left[s] += 1

    yield from visit(0, 0, None)


def enumerate_candidates(inv: Inventory, *, prune: bool = True) -> Iterator[Candidate]:
    """Every serial configuration of the inventory, one at a time (see module docstring).

    Args:
        inv: The inventory.
        prune: Use one surface per symmetry class (``False``: every allowed surface).
    """
    index = 0
    for length in range(inv.modules[0], inv.modules[1] + 1):
        for chain in _walk(inv, length, prune):
            stock = [inv.stock[s] for s, _ in chain]
            yield Candidate(index, tuple(s.type for s in stock), tuple(s.kind for s in stock),
                            tuple(code for _, code in chain))
            index += 1


def count_space(inv: Inventory, *, prune: bool = True) -> int:
    """How many candidates :func:`enumerate_candidates` yields, counted without
    enumerating them (dynamic programming over the remaining counts)."""
    total = 0
    for length in range(inv.modules[0], inv.modules[1] + 1):

        @cache
        def ways(position: int, left: tuple[int, ...], dof: int, out: Connector | None,
                 n: int = length) -> int:
            if position == n:
                return 1
            count = 0
            for s in _allowed(inv, position, out):
                if left[s] == 0:
                    continue
                rest = (*left[:s], left[s] - 1, *left[s + 1:])
                d = dof + inv.stock[s].dof
                if dof_feasible(inv, rest, d, n - position - 1):
                    codes = surface_choices(inv, s, position, n, prune)
                    if not inv.stock[s].outputs:  # no connectors: every code alike
                        count += len(codes) * ways(position + 1, rest, d, None)
                        continue
                    for code in codes:
                        count += ways(position + 1, rest, d, inv.stock[s].output(code))
            return count

        total += ways(0, tuple(s.count for s in inv.stock), 0, None)
    return total
