"""Which chains an inventory's modules can form: connectors that fit, joints that add up.

*Joins.* Where module types carry connectors (CoBRA module databases), module ``B`` can
follow module ``A`` on surface ``y`` only when ``A``'s connector there fits ``B``'s
mount connector: the rule of the robot files' join check
(:func:`acdm.description.joins.fits`, same type and size, opposite genders or both
hermaphroditic), so the enumeration never lists a candidate that would only be refused
when built. acdm's own types carry no connectors: every join fits.

*Joints.* :func:`dof_feasible` says whether the modules left can still bring a chain's
number of joints into the inventory's range, exactly, for modules of any number of
joints (a PowerBall has two).

>>> from acdm.design.inventory import load_inventory
>>> inv = load_inventory({"modules": {"Type1": 1, "Link100": 1}, "dof": 1})
>>> fits_after(inv, None, 1), dof_feasible(inv, (1, 0), 0, 1), dof_feasible(inv, (0, 1), 1, 0)
(True, True, True)
"""

from __future__ import annotations

from functools import lru_cache

from acdm.catalog.parts import Connector
from acdm.description.joins import fits
from acdm.design.inventory import Inventory

__all__ = ["dof_feasible", "fits_after", "output_connector"]


def output_connector(inv: Inventory, stock: int, code: int) -> Connector | None:
    """The connector on surface ``code`` of inventory module ``stock`` (``None``
    without connector data)."""
    return inv.stock[stock].output(code)


def fits_after(inv: Inventory, out: Connector | None, stock: int) -> bool:
    """Whether inventory module ``stock`` can be mounted on connector ``out`` (``None``:
    the chain's start, or a module without connector data)."""
    return fits(out, inv.stock[stock].mount)


@lru_cache(maxsize=1 << 16)
def _sums(counts: tuple[int, ...], k: int) -> frozenset[int]:
    """The joint totals of every choice of exactly ``k`` modules, ``counts[d]`` of them
    having ``d`` joints each."""
    reach = {(0, 0)}
    for d, c in enumerate(counts):
        if c:
            reach = {(used + t, total + t * d) for used, total in reach
                     for t in range(min(c, k - used) + 1)}
    return frozenset(total for used, total in reach if used == k)


def dof_feasible(inv: Inventory, left: tuple[int, ...], dof: int, positions_left: int
                 ) -> bool:
    """Whether ``positions_left`` more modules, drawn from the counts ``left`` (per
    inventory module), can bring a chain with ``dof`` joints into ``inv.dof``."""
    lo, hi = inv.dof
    if dof > hi:
        return False
    if positions_left == 0:
        return dof >= lo
    counts = [0] * (max(s.dof for s in inv.stock) + 1)
    for c, s in zip(left, inv.stock, strict=True):
        counts[s.dof] += c
    return any(lo <= dof + t <= hi for t in _sums(tuple(counts), positions_left))
