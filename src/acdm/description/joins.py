"""Join checks: is every connector the expression joins able to take its partner?

For every place where the expression mounts a module ``B`` on a surface ``y`` of a
module ``A`` (``A_y · B``, ``A_y × B``, and the first module of each branch of a sum on
its carrier), both types' connectors are compared when both types have connector data
(CoBRA module databases): the joined connectors need the same type and size and
opposite genders (female–male) or both hermaphroditic, as in CoBRA. acdm's own module
types carry no connector data; a join with one of them is not checked.

>>> from acdm.catalog.parts import Connector
>>> out = Connector("21_distal_connector", 1, "m", "schunk", (1.0,), "21_body_3")
>>> mount = Connector("12_proximal_connector", None, "m", "schunk", (1.0,), "12")
>>> print(join_problem("N2", out, "L3", mount))
N2 cannot carry L3: N2's connector '21_distal_connector' (male, type schunk, size 1) \
does not fit L3's mount connector '12_proximal_connector' (male, type schunk, size 1): \
genders must be opposite (female and male) or both hermaphroditic
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from acdm.algebra.ast import Cross, Expr, Parallel, Serial, Term, iter_nodes
from acdm.catalog.parts import Connector
from acdm.errors import RobotFileError

__all__ = ["check_joins", "fits", "join_problem", "joins"]


def fits(out: Connector | None, mount: Connector | None) -> bool:
    """Whether a module whose mount connector is ``mount`` may be joined to connector
    ``out`` of another: ``True`` when either side has no connector data (acdm's own
    types), else :meth:`Connector.joins` (the rule of the module docstring)."""
    return out is None or mount is None or out.joins(mount)


def join_problem(left: str, out: Connector, right: str, mount: Connector) -> str | None:
    """Why connector ``out`` of instance ``left`` cannot take ``mount`` of ``right``
    (``None`` when it can)."""
    if out.joins(mount):
        return None
    if out.type != mount.type:
        why = f"types differ ({out.type or '(none)'} and {mount.type or '(none)'})"
    elif out.size != mount.size:
        why = "sizes differ"
    else:
        why = "genders must be opposite (female and male) or both hermaphroditic"
    return (f"{left} cannot carry {right}: {left}'s connector {out.describe()} does not fit "
            f"{right}'s mount connector {mount.describe()}: {why}")


def _pairs(expression: Expr, attach: Mapping[str, int]) -> Iterator[tuple[Term, int | None,
                                                                          Term]]:
    """(carrier term, surface code or ``None`` for its default, mounted term)."""
    for node in iter_nodes(expression):
        if not isinstance(node, Serial | Cross):
            continue
        for left, right in zip(node.items, node.items[1:], strict=False):
            if isinstance(left, Parallel):
                continue  # a closed chain's platform: anchored by the legs' poses
            carrier = left.terms()[-1]
            if isinstance(right, Parallel):
                for branch in right.items:
                    first = branch.terms()[0]
                    yield carrier, attach.get(first.name, carrier.surface), first
            else:
                yield carrier, carrier.surface, right.terms()[0]


def joins(expression: Expr, attach: Mapping[str, int]) -> list[tuple[Term, int | None, Term]]:
    """Every join of the expression: (carrier term, its surface code, mounted term)."""
    return list(_pairs(expression, attach))


def check_joins(expression: Expr, by_name: Mapping[str, object], attach: Mapping[str, int],
                path: str) -> None:
    """Raise :class:`~acdm.errors.RobotFileError` for the first join whose connectors do
    not fit (see the module docstring); ``by_name`` maps instance names to instances."""
    for carrier, code, term in _pairs(expression, attach):
        a, b = by_name[carrier.name], by_name[term.name]
        ta, tb = getattr(a, "module_type", None), getattr(b, "module_type", None)
        if ta is None or tb is None or getattr(a, "dh", None) is not None \
                or getattr(b, "dh", None) is not None:
            continue
        out = ta.connector(ta.default_surface if code is None else code)
        mount = tb.connector(None)
        if out is None or mount is None or fits(out, mount):
            continue
        problem = join_problem(carrier.name, out, term.name, mount)
        if problem is not None:
            raise RobotFileError(problem, path=path, key_path=("expression",))
