"""``acdm diff A.yaml B.yaml``: the cheapest build plan from robot A to robot B.

Prints the operations (detach, turn, swap, attach) step by step with the robot after
each step (every one checked), or the plan as JSON (``--format json``);
``--png strip.png`` draws before, each step and after (``--pictures DIR``: one picture
per step and the strip); ``--cost swap=3`` changes an operation's cost;
``--bench-only`` uses only A's modules, ``--inventory FILE`` those of a design
inventory besides (docs/reconfiguration.md). Exit 0 (also when there is nothing to do).
"""

from __future__ import annotations

import argparse

from acdm.cli.common import EXIT_OK, Output
from acdm.errors import ModelError, quote

__all__ = ["add_parser", "run"]


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``diff`` command."""
    p = sub.add_parser(
        "diff", parents=[common], help="the build plan from robot A to robot B",
        description="The cheapest set of physical operations that turns the robot of file "
        "A into the robot of file B - detach a module at a connector, attach a module (from "
        "A's leftovers or the inventory), turn a connector to another surface, swap a module "
        "for another type - in an order that leaves a valid robot after every step.",
        epilog="example: acdm diff examples/paper-6dof.yaml "
        "examples/spherical-wrist-6dof.yaml --png plan.png")
    p.add_argument("a", metavar="A", help="robot file of the robot assembled now")
    p.add_argument("b", metavar="B", help="robot file of the robot wanted")
    p.add_argument("--cost", action="append", default=[], metavar="OP=VALUE",
                   help="cost of an operation (detach, attach, turn, swap; defaults 1, 1, "
                   "1, 2); repeat for several")
    p.add_argument("--png", metavar="FILE", help="write the picture strip (.png or .svg)")
    p.add_argument("--pictures", metavar="DIR", help="write one picture per step into DIR "
                   "(step-00-before.png, step-01.png, ..., and strip.png)")
    stock = p.add_mutually_exclusive_group()
    stock.add_argument("--bench-only", action="store_true",
                       help="use only robot A's own modules (no module from the inventory)")
    stock.add_argument("--inventory", metavar="FILE",
                       help="the modules there are besides A's own: a design inventory file "
                       "(its 'modules' counts; docs/reconfiguration.md)")
    p.set_defaults(run=run)


def _costs(items: list[str]) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise ModelError(f"--cost takes OP=VALUE (e.g. swap=3), got {quote(item)}")
    return out


def run(args: argparse.Namespace, out: Output) -> int:
    """Compute and print the plan."""
    from acdm.io.robot_file import load_description
    from acdm.reconfig.api import reconfiguration

    costs = _costs(args.cost)
    inventory: dict[str, int] | None = {} if args.bench_only else None
    if args.inventory:
        from acdm.design.inventory import load_inventory

        inventory = {s.type: s.count for s in load_inventory(args.inventory).stock}
    plan = reconfiguration(load_description(args.a), load_description(args.b), costs=costs,
                           inventory=inventory)
    data = plan.to_data()
    extra = ""
    if args.png:
        from acdm.viz.plan_strip import save_plan_strip

        data["picture"] = str(save_plan_strip(plan, args.png))
        extra += f"\npicture: {data['picture']}"
    if args.pictures:
        from acdm.viz.plan_pictures import save_plan_pictures

        data["pictures"] = [str(p) for p in save_plan_pictures(plan, args.pictures)]
        extra += f"\npictures: {len(data['pictures'])} files in {args.pictures}"
    out.emit(data, lambda: plan.text() + extra)
    return EXIT_OK
