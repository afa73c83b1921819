"""The ACDM expression tree: frozen, canonical, hashable.

Nodes are built in canonical form and cannot be built otherwise: a :class:`Serial`
never holds a :class:`Serial`, a :class:`Cross` never holds a :class:`Cross`, a
:class:`Parallel` never holds a :class:`Parallel` and keeps its branches sorted.
Equality and hashing therefore decide "same configuration expression". Use the
smart constructors :func:`serial`, :func:`cross` and :func:`parallel` to combine
expressions; they flatten and sort for you.

>>> r1, r2, r3 = Term(Kind.R, 1), Term(Kind.R, 2), Term(Kind.R, 3)
>>> serial(r1, serial(r2, r3)) == serial(serial(r1, r2), r3)
True
>>> parallel(r1, r2) == parallel(r2, r1)
True
>>> serial(r1, r2) == serial(r2, r1)
False
>>> serial(r1, cross(r2, r3)).dof
3
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TypeAlias, cast

from acdm.algebra.notation import UNICODE, Style
from acdm.errors import ExpressionError, NestingDepthError

__all__ = [
    "MAX_DEPTH",
    "Cross",
    "Expr",
    "Kind",
    "Parallel",
    "Serial",
    "Span",
    "Term",
    "cross",
    "iter_nodes",
    "parallel",
    "render",
    "serial",
    "sort_key",
]

#: Deepest operator nesting an expression may have. Real robots need a handful of
#: levels; the cap keeps every tree walk (hash, print, compare) far from Python's
#: recursion limit.
MAX_DEPTH = 100


class Kind(StrEnum):
    """Kind of a module term.

    ``R`` rotary joint, ``D`` displacement (prismatic) joint, ``L`` connecting rod
    (link), ``N`` generic module whose kind comes from its binding in a robot file.
    """

    R = "R"
    D = "D"
    L = "L"
    N = "N"


@dataclass(frozen=True, slots=True)
class Span:
    """Where a node came from in the source text (1-based, end exclusive)."""

    line: int
    column: int
    end_line: int
    end_column: int


def _fail(message: str, span: Span | None) -> ExpressionError:
    if span is None:
        return ExpressionError(message)
    return ExpressionError(message, line=span.line, column=span.column)


@dataclass(frozen=True)
class Term:
    """One module instance, ``R^x_y``.

    Attributes:
        kind: Module kind (R, D, L or N).
        position: Position number ``x``: the instance's id, unique in a robot.
            ``None`` only when the whole expression is this single module.
        surface: Combination-surface code ``y``: the surface of this module the next
            module is joined to. ``None`` means the module type's default surface.
        span: Source location (not part of equality).
    """

    kind: Kind
    position: int | None = None
    surface: int | None = None
    span: Span | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.kind, Kind):
            object.__setattr__(self, "kind", Kind(self.kind))
        for name in ("position", "surface"):
            value = getattr(self, name)
            if value is not None and (not isinstance(value, int) or value < 0):
                raise _fail(f"{name} number must be a non-negative integer, got {value!r}",
                            self.span)

    @property
    def depth(self) -> int:
        """Nesting depth: 0 for a term."""
        return 0

    @property
    def name(self) -> str:
        """Instance name as used for bindings in robot files: ``R1``, ``L5``."""
        return f"{self.kind.value}{'' if self.position is None else self.position}"

    @property
    def dof(self) -> int | None:
        """Joint variables of this term: 1 for R and D, 0 for L, ``None`` for N."""
        return _TERM_DOF[self.kind]

    def terms(self) -> tuple[Term, ...]:
        """The module instances, in order."""
        return (self,)

    def __str__(self) -> str:
        return render(self, UNICODE)


_TERM_DOF: dict[Kind, int | None] = {Kind.R: 1, Kind.D: 1, Kind.L: 0, Kind.N: None}


@dataclass(frozen=True)
class _Group:
    """Shared behaviour of the operator nodes."""

    items: tuple[Expr, ...]
    depth: int = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        if not isinstance(self.items, tuple):
            object.__setattr__(self, "items", tuple(self.items))
        depth = 1 + max((item.depth for item in self.items), default=0)
        if depth > MAX_DEPTH:
            raise NestingDepthError(
                f"expression nested {depth} levels deep; at most {MAX_DEPTH} are allowed")
        object.__setattr__(self, "depth", depth)
        self._validate()

    def _validate(self) -> None:  # pragma: no cover - overridden
        raise NotImplementedError

    def terms(self) -> tuple[Term, ...]:
        """The module instances, in the order the expression gives them."""
        return tuple(node for node in iter_nodes(cast("Expr", self)) if isinstance(node, Term))

    @property
    def dof(self) -> int | None:
        """Number of joint variables (R and D terms); ``None`` while N terms remain.

        For a closed chain this counts joint variables, not mobility (see the
        parallel model for the Grübler–Kutzbach count).
        """
        total = 0
        for term in self.terms():
            dof = term.dof
            if dof is None:
                return None
            total += dof
        return total

    def __str__(self) -> str:
        return render(cast("Expr", self), UNICODE)


@dataclass(frozen=True)
class Serial(_Group):
    """Serial connection ``N1 · N2 · …`` (the paper's dot product)."""

    def _validate(self) -> None:
        if len(self.items) < 2:
            raise ExpressionError("a serial connection needs at least two operands")
        for item in self.items:
            if isinstance(item, Serial):
                raise ExpressionError("Serial may not directly hold Serial; use serial()")


@dataclass(frozen=True)
class Cross(_Group):
    """Multi-DOF joint ``N1 × N2 × …``: joints joined at one point, axes intersecting."""

    def _validate(self) -> None:
        if len(self.items) < 2:
            raise ExpressionError("a multi-DOF joint (×) needs at least two operands")
        for item in self.items:
            if isinstance(item, Term):
                if item.kind is Kind.L:
                    raise _fail(
                        f"'×' joins joints into a multi-DOF joint, but {item.name} is a link "
                        "(L); use '·' to connect a link, or an R, D or N module here",
                        item.span)
            elif isinstance(item, Cross):
                raise ExpressionError("Cross may not directly hold Cross; use cross()")
            else:
                first = item.terms()[0]
                op = "a serial chain (·)" if isinstance(item, Serial) else "a parallel group (+)"
                raise _fail(
                    f"'×' joins joints at one point, but this operand is {op}; "
                    "each operand of '×' must be a single R, D or N module", first.span)


@dataclass(frozen=True)
class Parallel(_Group):
    """Parallel connection ``N1 + N2 + …``: branches as a set (kept sorted)."""

    def _validate(self) -> None:
        if len(self.items) < 2:
            raise ExpressionError("a parallel group (+) needs at least two branches")
        for item in self.items:
            if isinstance(item, Parallel):
                raise ExpressionError("Parallel may not directly hold Parallel; use parallel()")
        keys = [sort_key(item) for item in self.items]
        if keys != sorted(keys):
            raise ExpressionError("Parallel branches must be sorted; use parallel()")

    @property
    def branches(self) -> tuple[Expr, ...]:
        """The branches, in canonical order."""
        return self.items


Expr: TypeAlias = Term | Serial | Cross | Parallel


def iter_nodes(expr: Expr) -> Iterator[Expr]:
    """Yield every node of ``expr`` in pre-order, left to right (iterative walk).

    >>> [str(n) for n in iter_nodes(serial(Term(Kind.R, 1), Term(Kind.L, 2)))]
    ['R¹ · L²', 'R¹', 'L²']
    """
    stack: list[Expr] = [expr]
    while stack:
        node = stack.pop()
        yield node
        if not isinstance(node, Term):
            stack.extend(reversed(node.items))


_TAG = {Term: 0, Serial: 1, Cross: 2, Parallel: 3}


def sort_key(expr: Expr) -> tuple[object, ...]:
    """A total order on expressions, used to keep ``+`` branches canonical."""
    if isinstance(expr, Term):
        return (0, expr.kind.value, -1 if expr.position is None else expr.position,
                -1 if expr.surface is None else expr.surface)
    return (_TAG[type(expr)], tuple(sort_key(item) for item in expr.items))


def _flatten(cls: type[_Group], operands: tuple[Expr, ...]) -> tuple[Expr, ...]:
    flat: list[Expr] = []
    for operand in operands:
        if isinstance(operand, cls):
            flat.extend(operand.items)
        else:
            flat.append(operand)
    return tuple(flat)


def serial(*operands: Expr) -> Expr:
    """Serial connection of ``operands``, flattened; one operand is returned as is."""
    flat = _flatten(Serial, operands)
    return flat[0] if len(flat) == 1 else Serial(flat)


def cross(*operands: Expr) -> Expr:
    """Multi-DOF joint of ``operands``, flattened; one operand is returned as is."""
    flat = _flatten(Cross, operands)
    return flat[0] if len(flat) == 1 else Cross(flat)


def parallel(*operands: Expr) -> Parallel:
    """Parallel connection of ``operands``, flattened and sorted (needs ≥ 2 branches)."""
    flat = _flatten(Parallel, operands)
    if len(flat) < 2:
        span = flat[0].terms()[0].span if flat else None
        raise _fail("a parallel group (+) needs at least two branches", span)
    return Parallel(tuple(sorted(flat, key=sort_key)))


def render(expr: Expr, style: Style) -> str:
    """``expr`` written in ``style`` (:mod:`acdm.algebra.notation`); parentheses go around
    a parallel group or a multi-DOF joint inside a serial chain, nowhere else."""
    # Recursion is bounded by MAX_DEPTH (the constructors refuse deeper trees).
    if isinstance(expr, Term):
        return style.term(expr)
    if isinstance(expr, Serial):
        parts = []
        for item in expr.items:
            text = render(item, style)
            if isinstance(item, Parallel | Cross):
                text = f"{style.open}{text}{style.close}"
            parts.append(text)
        return style.serial.join(parts)
    joiner = style.cross if isinstance(expr, Cross) else style.parallel
    return joiner.join(render(item, style) for item in expr.items)
