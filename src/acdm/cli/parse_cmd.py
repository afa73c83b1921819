"""``acdm parse EXPR``: canonical form, operator tree, DOF and instances."""

from __future__ import annotations

import argparse

from acdm.algebra import parse, to_ascii, to_latex, to_unicode
from acdm.algebra.printers import format_tree
from acdm.cli.common import EXIT_OK, Output


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``parse`` command."""
    p = sub.add_parser("parse", parents=[common],
                       help="parse a configuration expression and show its structure",
                       description="Parse an ACDM expression and print its canonical form "
                       "(Unicode, ASCII, LaTeX), the operator tree, the DOF and the instances.")
    p.add_argument("expression", help='the expression, e.g. "R1·(R2×R3)·L4 + D5" '
                   "(use - to read it from standard input)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Parse ``args.expression`` and print what it describes."""
    text = args.expression
    if text == "-":
        text = args.stdin.read()
    expr = parse(text)
    terms = expr.terms()
    data = {
        "canonical": to_unicode(expr),
        "ascii": to_ascii(expr),
        "latex": to_latex(expr),
        "dof": expr.dof,
        "instances": [
            {"name": t.name, "kind": t.kind.value, "position": t.position, "surface": t.surface}
            for t in terms
        ],
        "tree": format_tree(expr),
    }

    def text_view() -> str:
        dof = "unknown until N modules are bound" if expr.dof is None else str(expr.dof)
        lines = [
            f"canonical: {data['canonical']}",
            f"ascii:     {data['ascii']}",
            f"latex:     {data['latex']}",
            f"DOF:       {dof}",
            f"instances: {len(terms)}",
        ]
        for t in terms:
            surface = "default" if t.surface is None else str(t.surface)
            lines.append(f"  {t.name:<8} kind {t.kind.value}  surface {surface}")
        lines.append("tree:")
        lines.extend("  " + line for line in format_tree(expr).splitlines())
        return "\n".join(lines)

    out.emit(data, text_view)
    return EXIT_OK
