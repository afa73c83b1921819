"""Resolve named sub-expressions: statements → one canonical expression tree.

A text holds definitions (``wrist = R5 × R6``) in any order and exactly one robot
expression. Resolution checks the names (defined once, every use defined, no cycle),
then builds every definition once, in dependency order, and substitutes the built trees.
Every walk here is iterative; definition graphs of any size cannot overflow the stack.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Iterator

from acdm.algebra._raw import LineMap, Raw, RawDef, RawOp, RawRef, RawTerm, iter_raw
from acdm.algebra.ast import Expr, Kind, Parallel, Serial, Term, cross, parallel, serial
from acdm.algebra.checks import check_expression
from acdm.errors import ExpressionError, NestingDepthError, ParseError

__all__ = ["MAX_EXPANSION", "resolve", "x_hint"]

#: Most module terms the robot expression and the unused definitions may expand to in
#: all: each is built once with its names inlined, so this bounds the work of a text.
MAX_EXPANSION = 200_000

_TERMISH = re.compile(r"[RDLN][0-9]*(?:_[0-9]+)?")


def x_hint(name: str) -> str | None:
    """``"R1 x R2"`` when ``name`` reads as terms glued by ``x`` (``R1xR2``), else ``None``.

    >>> x_hint("R1xR2xD3")
    'R1 x R2 x D3'
    >>> x_hint("wrist") is None
    True
    """
    parts = name.split("x")
    if len(parts) > 1 and all(_TERMISH.fullmatch(part) for part in parts):
        return " x ".join(parts)
    return None


class _Resolver:
    def __init__(self, source: str, lines: LineMap, defs: dict[str, RawDef]) -> None:
        self.source = source
        self.lines = lines
        self.defs = defs

    def fail(self, message: str, offset: int, text: str = "",
             cls: type[ParseError] = ExpressionError) -> ParseError:
        line, column = self.lines.locate(offset)
        return cls(message, source=self.source, line=line, column=column, text=text)

    def where(self, offset: int) -> str:
        line, column = self.lines.locate(offset)
        return f"{line}:{column}"

    # ------------------------------------------------------------------ names
    def undefined(self, ref: RawRef, defined: list[str]) -> ParseError:
        message = f"undefined name `{ref.name}`"
        hints: list[str] = []
        split = x_hint(ref.name)
        if split:
            hints.append(f"did you mean `{split}`? ('x' is the cross operator only with "
                         "spaces or parentheses around it)")
        if ref.name[:1] in "rdln" and _TERMISH.fullmatch(ref.name[0].upper() + ref.name[1:]):
            hints.append(f"module kinds are upper-case: did you mean {ref.name.capitalize()}?")
        close = difflib.get_close_matches(ref.name, defined, n=3)
        if close:
            hints.append("did you mean " + " or ".join(f"`{c}`" for c in close) + "?")
        if not hints:
            hints.append(f"define it on its own line, e.g. `{ref.name} = R1 · R2`")
        return self.fail(message + "; " + "; ".join(hints), ref.start, ref.name)

    def order(self, defs: dict[str, RawDef], refs: dict[str, list[RawRef]]) -> list[str]:
        """Definitions in dependency order (iterative DFS); raise on a cycle."""
        state: dict[str, int] = {}  # 1: on the current path, 2: done
        order: list[str] = []
        for root in defs:
            if root in state:
                continue
            state[root] = 1
            path = [root]
            stack: list[Iterator[RawRef]] = [iter(refs[root])]
            while stack:
                for ref in stack[-1]:
                    seen = state.get(ref.name, 0)
                    if seen == 1:
                        cycle = [*path[path.index(ref.name):], ref.name]
                        names = [f"`{name}`" for name in cycle]
                        if len(names) > 9:
                            names = [*names[:4], f"… ({len(cycle) - 1} names) …", *names[-3:]]
                        shown = " → ".join(names)
                        raise self.fail(
                            f"recursive definition: {shown}; a name cannot be defined in "
                            "terms of itself", ref.start, ref.name)
                    if seen == 0:
                        state[ref.name] = 1
                        path.append(ref.name)
                        stack.append(iter(refs[ref.name]))
                        break
                else:
                    stack.pop()
                    name = path.pop()
                    state[name] = 2
                    order.append(name)
        return order

    # ------------------------------------------------------------------ building
    def deref(self, node: Raw) -> Raw:
        """``node``, or for a name the body it stands for (through names of names)."""
        while isinstance(node, RawRef):
            node = self.defs[node.name].body
        return node

    def operands(self, node: RawOp) -> list[Raw]:
        """The operands of ``node`` with operands of the same operator spliced in, also
        through names: ``a = R1 · R2`` in ``a · R3`` gives R1, R2, R3. So a chain of
        definitions is flattened once, not copied at every level (linear, not quadratic)."""
        out: list[Raw] = []
        stack = list(reversed(node.items))
        while stack:
            item = stack.pop()
            target = self.deref(item)
            if isinstance(target, RawOp) and target.op == node.op:
                stack.extend(reversed(target.items))
            else:
                out.append(item)  # as written: errors point at the name, not its body
        return out

    def build(self, root: Raw) -> Expr:
        """Bottom-up construction with an explicit stack (post-order), names inlined."""
        todo: list[tuple[Raw, list[Raw] | None]] = [(root, None)]
        values: list[Expr] = []
        while todo:
            node, items = todo.pop()
            node = self.deref(node)
            if isinstance(node, RawTerm):
                values.append(Term(Kind(node.kind), node.position, node.surface,
                                   span=self.lines.span(node.start, node.end)))
            elif not isinstance(node, RawOp):  # pragma: no cover - deref removes names
                raise AssertionError(node)
            elif items is None:
                items = self.operands(node)
                todo.append((node, items))
                todo.extend((item, None) for item in reversed(items))
            else:
                count = len(items)
                operands = values[-count:]
                del values[-count:]
                values.append(self.combine(node, items, operands))
        return values[0]

    def combine(self, node: RawOp, items: list[Raw], operands: list[Expr]) -> Expr:
        try:
            if node.op == "serial":
                return serial(*operands)
            if node.op == "cross":
                return cross(*operands)
            return parallel(*operands)
        except NestingDepthError as error:
            raise self.fail(error.message, node.start, cls=NestingDepthError) from None
        except ExpressionError as error:
            offset = node.start
            for raw, value in zip(items, operands, strict=True):
                if isinstance(value, Serial | Parallel) or (
                        isinstance(value, Term) and value.kind is Kind.L):
                    offset = raw.start
                    break
            raise self.fail(error.message, offset) from None


def _references(root: Raw) -> list[RawRef]:
    return [node for node in iter_raw(root) if isinstance(node, RawRef)]


def resolve(statements: list[RawDef | Raw], source: str, lines: LineMap) -> Expr:
    """Turn parsed statements into the robot's canonical expression tree.

    Raises:
        ExpressionError: No robot expression or more than one, a name defined twice,
            an undefined or recursive name, a name used twice in one expression, or a
            failed :func:`~acdm.algebra.checks.check_expression`.
    """
    defs: dict[str, RawDef] = {}
    resolver = _Resolver(source, lines, defs)
    robots: list[Raw] = []
    for statement in statements:
        if isinstance(statement, RawDef):
            if statement.name in defs:
                first = defs[statement.name]
                raise resolver.fail(
                    f"`{statement.name}` is defined twice (first at "
                    f"{resolver.where(first.start)}); a name may be defined only once",
                    statement.start, statement.name)
            defs[statement.name] = statement
        else:
            robots.append(statement)
    if not robots:
        first_def = next(iter(defs.values()))
        raise resolver.fail(
            "no robot expression: every statement is a definition `name = ...`; add a line "
            f"with the robot's expression, e.g. `{first_def.name}`", first_def.start)
    if len(robots) > 1:
        raise resolver.fail(
            "more than one robot expression (the first is at "
            f"{resolver.where(robots[0].start)}); only one statement may be the robot's "
            "expression; name the others with `name = ...`", robots[1].start)
    robot = robots[0]

    refs = {name: _references(d.body) for name, d in defs.items()}
    robot_refs = _references(robot)
    missing = [r for group in (robot_refs, *refs.values()) for r in group if r.name not in defs]
    if missing:
        raise resolver.undefined(min(missing, key=lambda r: r.start), list(defs))

    order = resolver.order(defs, refs)
    # An expansion without repeated names holds each term token at most once, so a
    # count above the number of term tokens proves a repeat (and stops blow-up).
    budget = sum(1 for s in statements for n in iter_raw(s.body if isinstance(s, RawDef) else s)
                 if isinstance(n, RawTerm))
    counts: dict[str | None, int] = {}
    for name in [*order, None]:
        body = robot if name is None else defs[name].body
        uses = robot_refs if name is None else refs[name]
        _no_repeated_use(resolver, uses)
        count = sum(1 for n in iter_raw(body) if isinstance(n, RawTerm))
        count = min(budget + 1, count + sum(counts[r.name] for r in uses))
        if count > budget:
            where = body.start if name is None else defs[name].start
            raise resolver.fail(
                "this expression repeats module instances: a name is used more than once "
                "through other names; each module instance may appear only once", where)
        counts[name] = count
    # A definition used elsewhere is checked as part of its users; build and check the
    # others (unused definitions, then the robot), each once with its names inlined.
    used = {r.name for group in refs.values() for r in group} | {r.name for r in robot_refs}
    roots: list[str | None] = [name for name in order if name not in used]
    roots.append(None)
    if sum(counts[name] for name in roots) > MAX_EXPANSION:
        raise resolver.fail(
            f"the definitions expand to more than {MAX_EXPANSION} module terms in all "
            "(the robot and every unused definition are built and checked); remove unused "
            "definitions", robot.start)
    for name in roots:
        expr = resolver.build(robot if name is None else defs[name].body)
        check_expression(expr, source)
    return expr


def _no_repeated_use(resolver: _Resolver, uses: list[RawRef]) -> None:
    first: dict[str, RawRef] = {}
    for ref in uses:
        if ref.name in first:
            raise resolver.fail(
                f"`{ref.name}` is used twice in one expression (first at "
                f"{resolver.where(first[ref.name].start)}); each use would repeat the same "
                "module instances; define a copy with its own position numbers",
                ref.start, ref.name)
        first[ref.name] = ref

