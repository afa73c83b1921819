"""Before a command runs: the compiled kernels if they are built, else the numpy ones.

Compiling acdm's numba kernels takes about 125 s of CPU (70 s wall) on an idle 2-core machine
(:mod:`acdm.kinematics.kernels.warm`: five groups, the kinematics group first, then the
others shared out among at most one process per core). Nothing is compiled behind the
user's back and nothing is left running after a command: until the kernels are built, a
command says so in one line on standard error and answers with the numpy kernels (the
same results; slower on large batches); ``acdm warm-up`` builds them, in the foreground
with a progress bar, or with ``--background`` in processes that outlive it because the user asked.
``acdm design`` and ``acdm simulate``, whose work is long, build them first themselves
(a progress bar on a terminal, a line every few seconds otherwise); an interrupted build
is stopped with its command. ``ACDM_KERNELS=numpy`` or ``numba`` skips all of this (the
kernels asked for are used, compiled in the foreground if need be).
"""

from __future__ import annotations

import importlib.util
import os
import time
from typing import TextIO

from acdm.kinematics.kernels import backend, warm

__all__ = ["ONE_SHOT_COMMANDS", "WAITING_COMMANDS", "build", "compile_all", "groups",
           "one_shot", "prepare"]

#: Commands that build the kernels first rather than run on the numpy kernels.
WAITING_COMMANDS = frozenset({"design", "simulate"})
#: Commands that compute a handful of poses, solves or torques: the numpy kernels answer
#: them in microseconds, while loading numba and its cached kernels costs about 0.8 s of
#: CPU, so they use numpy whether the kernels are built or not (``acdm fk`` 1.4 → 0.7 s
#: of CPU on the paper robot). ``ik --collision-free`` and ``check --collisions`` sample
#: many configurations and are not among them.
ONE_SHOT_COMMANDS = frozenset({"fk", "dh", "model", "parse", "catalog", "torque", "ik",
                               "diff", "export", "import"})
POLL = 0.25


def groups() -> tuple[warm.Group, ...]:
    """Every kernel group (compiled in at most one process per core,
    :func:`acdm.kinematics.kernels.warm.plan`)."""
    from acdm.collision.kernel_group import GROUP as COLLISION_GROUP
    from acdm.design.kernel_group import GROUP as DESIGN_GROUP
    from acdm.ik.kernels import CLOSED_GROUP
    from acdm.ik.kernels import GROUP as IK_GROUP

    return (warm.GROUP, IK_GROUP, CLOSED_GROUP, COLLISION_GROUP, DESIGN_GROUP)


def _seconds(x: float) -> str:
    return f"{max(1, round(x))} s"


def _so_far(p: warm.Progress) -> str:
    if p.elapsed <= p.expected:
        return f"{_seconds(p.elapsed)} of about {_seconds(p.expected)}"
    return f"{_seconds(p.elapsed)} so far, about {_seconds(p.expected)} on an idle machine"


def one_shot(command: str, options: object = None) -> bool:
    """Whether ``command`` (with its parsed ``options``) is one of
    :data:`ONE_SHOT_COMMANDS` and asks for no sampling."""
    return command in ONE_SHOT_COMMANDS and not (
        getattr(options, "collision_free", False) or getattr(options, "collisions", None))


def prepare(command: str, err: TextIO, options: object = None) -> None:
    """Before ``command`` runs: choose the kernels (see the module docstring); nothing is
    left to say after it, since nothing runs in the background unasked."""
    # ``acdm serve`` chooses per request itself (acdm.web.kernels: numpy until its
    # background compile is done)
    if command in ("warm-up", "serve") or os.environ.get("ACDM_KERNELS", "").strip().lower() in (
            "numpy", "numba"):
        return
    if one_shot(command, options):
        backend.select("numpy")
        return
    if importlib.util.find_spec("numba") is None:
        return
    every = groups()
    if warm.is_compiled(every):
        return
    now = warm.progress(every)
    if command in WAITING_COMMANDS:
        err.write(f"building the compiled kernels first, about {_seconds(now.expected)} "
                  "(once; `acdm warm-up` does it ahead)\n")
        err.flush()
        try:
            build(every, err)
        except OSError as exc:  # no cache directory we may write: compile in the foreground
            err.write(f"(cannot compile in parallel processes: {exc}; compiling here)\n")
        return
    if now.running:
        err.write(f"the kernels are compiling in the background ({now.done} of {now.total} "
                  f"groups ready, {_so_far(now)}); this command uses the numpy kernels\n")
    else:
        err.write("the compiled kernels are not built yet, so this command uses the numpy "
                  "kernels (the same results, slower on large batches); `acdm warm-up` "
                  f"builds them once, about {_seconds(now.expected)}\n")
    err.flush()
    backend.select("numpy")


def compile_all(err: TextIO) -> None:
    """Compile every kernel group now (in parallel processes, waited for, progress on
    ``err``) unless they are compiled: what ``acdm warm-up``, a test run or a docs build
    does first, so that the commands it runs print no notice."""
    every = groups()
    if importlib.util.find_spec("numba") is None or warm.is_compiled(every):
        return
    build(every, err)


def build(every: tuple[warm.Group, ...], err: TextIO) -> None:
    """Start the compile of ``every`` and wait for it (:func:`_wait`); interrupted, its
    processes are stopped too, so nothing outlives the command."""
    warm.start(every)
    try:
        _wait(every, err)
    except BaseException:
        warm.stop(every)
        raise
    finally:
        warm.reap(every)


def _wait(every: tuple[warm.Group, ...], err: TextIO) -> None:
    """Wait for the background compile, showing its progress."""
    from tqdm import tqdm

    p = warm.progress(every)
    expected = max(p.expected, 1.0)
    terminal = err.isatty()
    with tqdm(total=round(expected), desc="compiling the kernels", unit="s", file=err,
              disable=not terminal, leave=False) as bar:
        last_line = time.monotonic()
        while p.running:
            time.sleep(POLL)
            p = warm.progress(every)
            bar.n = min(round(p.elapsed), bar.total)
            bar.set_postfix_str(f"{p.done}/{p.total} groups")
            if not terminal and time.monotonic() - last_line >= 5.0:
                err.write(f"compiling the kernels: {p.done} of {p.total} groups ready "
                          f"after {_seconds(p.elapsed)}\n")
                err.flush()
                last_line = time.monotonic()
    if p.done < p.total:
        err.write("the background compile stopped before it finished; compiling here\n")
