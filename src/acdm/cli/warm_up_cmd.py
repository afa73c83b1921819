"""``acdm warm-up``: build the compiled (numba) kernels now, once per installation.

Until they are built, commands answer with the numpy kernels and say so
(:mod:`acdm.cli.kernel_notice`); nothing compiles unasked. This command compiles the
kernel groups in at most one process per core (:func:`acdm.kinematics.kernels.warm.plan`)
and waits for them (a progress bar on a terminal); ``--background`` starts them and
returns at once, the processes outliving the command because the user asked for that.
"""

from __future__ import annotations

import argparse
import importlib.util
import time

from acdm.cli.common import EXIT_OK, Output


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser],
               common: argparse.ArgumentParser) -> None:
    """Register the ``warm-up`` command."""
    p = sub.add_parser("warm-up", parents=[common],
                       help="build the compiled kernels now (once per installation)",
                       description="Compile acdm's numba kernels (FK, Jacobians, IK, "
                       "collisions) into numba's cache, so that later commands use them. "
                       "Until then commands use the numpy kernels (the same results).")
    p.add_argument("--background", action="store_true",
                   help="start the compile in background processes and return at once")
    p.set_defaults(run=run)


def run(args: argparse.Namespace, out: Output) -> int:
    """Build the kernels (or start building them) and say how it went."""
    from acdm.cli.kernel_notice import build, groups
    from acdm.kinematics.kernels import warm

    if importlib.util.find_spec("numba") is None:
        out.emit({"compiled": False, "reason": "numba is not installed"},
                 lambda: "numba is not installed: acdm uses its numpy kernels")
        return EXIT_OK
    every = groups()
    if warm.is_compiled(every):
        out.emit({"compiled": True, "groups": len(every), "seconds": 0.0},
                 lambda: f"the compiled kernels are built ({len(every)} groups)")
        return EXIT_OK
    if args.background:
        now = warm.start(every)
        out.emit({"compiled": False, "background": True, "groups": now.total,
                  "expected_seconds": now.expected},
                 lambda: f"compiling {now.total - now.done} kernel group(s) in background "
                 f"processes, about {now.expected:.0f} s; commands use the numpy kernels "
                 "until they are ready")
        return EXIT_OK
    start = time.monotonic()
    build(every, out.stderr)
    seconds = time.monotonic() - start
    done = warm.is_compiled(every)
    out.emit({"compiled": done, "groups": len(every), "seconds": round(seconds, 1)},
             lambda: (f"the compiled kernels are built ({len(every)} groups, {seconds:.0f} s)"
                      if done else "the compile did not finish; commands use the numpy "
                      "kernels (see the log in numba's cache folder)"))
    return EXIT_OK if done else 1
