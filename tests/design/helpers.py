"""Shared pieces of the design tests: small inventories and tasks, a brute-force
enumerator written independently of :mod:`acdm.design.enumerate`."""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from typing import Any

from acdm.design.enumerate import Candidate
from acdm.design.evaluate import build_robot
from acdm.design.inventory import Inventory, load_inventory
from acdm.design.signature import mechanism_signature
from acdm.design.task import Task, load_task

#: Small inventories, each with a few hundred assemblies at most.
SMALL: dict[str, dict[str, Any]] = {
    "two-joints-link-any-tool": {"modules": {"Type2": 1, "Type3": 1, "Link100": 1}, "dof": 2,
                                 "tool_surface": "any"},
    "linear-axis": {"modules": {"Type2": 2, "Link100": 1, "Linear150": 1},
                    "dof": {"min": 2, "max": 3}, "module_count": {"min": 2, "max": 3},
                    "surfaces": [1, 2, 3]},
    "two-links-tool-offset": {"modules": {"Type3": 2, "Link100": 2}, "dof": 2,
                              "module_count": {"min": 3, "max": 4}, "surfaces": [1, 2, 3],
                              "tool": {"xyz": [10, 0, 30]}},
    "fixed-base": {"modules": {"Type1": 1, "Type2": 1, "Type3": 1, "Link100": 1}, "dof": 3,
                   "base": {"type": "Type1"}, "surfaces": [1, 2, 4],
                   "module_count": {"min": 3, "max": 4}},
}

#: The inventory of the search tests: 144 enumerated candidates, 132 mechanisms.
SEARCH_INVENTORY: dict[str, Any] = {
    "name": "small", "modules": {"Type2": 1, "Type3": 2, "Link100": 1}, "dof": 3,
    "module_count": {"min": 3, "max": 4}, "surfaces": [1, 2, 3]}

SEARCH_TASK: dict[str, Any] = {
    "name": "two-points", "targets": [{"xyz": [300, 0, 300]}, {"xyz": [0, 250, 350]}],
    "payload": {"mass": 1}, "torque_margin": 0.1, "ik": {"restarts": 3}}


def small_inventory(name: str) -> Inventory:
    return load_inventory(SMALL[name])


def search_problem() -> tuple[Inventory, Task]:
    return load_inventory(SEARCH_INVENTORY), load_task(SEARCH_TASK)


def brute_force(inv: Inventory) -> Iterator[Candidate]:
    """Every assembly the inventory allows, by plain products over types and surfaces
    (no symmetry, no pruning during the walk: constraints are checked at the end)."""
    stock = inv.stock
    for length in range(inv.modules[0], inv.modules[1] + 1):
        for chain in itertools.product(range(len(stock)), repeat=length):
            if any(chain.count(i) > s.count for i, s in enumerate(stock)):
                continue
            dof = sum(1 for i in chain if stock[i].kind != "L")
            if not inv.dof[0] <= dof <= inv.dof[1]:
                continue
            if inv.base is not None and chain[0] != inv.base[0]:
                continue
            options = []
            for p, i in enumerate(chain):
                codes: tuple[int, ...] = stock[i].surfaces
                if p == length - 1 and inv.tool_surface == "default":
                    codes = (stock[i].default_surface,)
                if p == 0 and inv.base is not None and inv.base[1] is not None:
                    codes = (inv.base[1],)
                options.append(codes)
            for surfaces in itertools.product(*options):
                yield Candidate(-1, tuple(stock[i].type for i in chain),
                                tuple(stock[i].kind for i in chain), tuple(surfaces))


def signature(inv: Inventory, c: Candidate) -> str:
    return mechanism_signature(build_robot(inv, c))


def two_worker_cluster() -> Iterator[Any]:
    """An embedded Dask cluster of two single-threaded worker processes on 127.0.0.1,
    with acdm's worker environment (for module-scoped fixtures)."""
    import distributed

    from acdm.design.cluster import WORKER_ENV

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,  # type: ignore[no-untyped-call]
                                  host="127.0.0.1", dashboard_address=None,
                                  env=WORKER_ENV) as c:
        yield c
