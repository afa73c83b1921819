"""The first command after installing acdm: the kernels compile once, in the background.

Compiling acdm's numba kernels takes about 20 s (:mod:`acdm.kinematics.kernels.warm`);
a command that had to wait for it would look hung. So, when the kernels are not in
numba's cache yet, the first command (any command) starts one background process per
kernel group, says so in one line on standard error ("compiling the kernels once,
about N s"), and answers with the numpy kernels (the same results; slower only on
large batches). Commands run while the compile is under way say how far it is; once it
is done, commands load the compiled kernels from the cache. ``acdm design``, whose
searches are long, waits for the compile instead, with a progress bar on a terminal
(a line every few seconds otherwise). ``ACDM_KERNELS=numpy`` or ``numba`` skips all of
this (the kernels asked for are used, compiled in the foreground if need be).
"""

from __future__ import annotations

import importlib.util
import os
import time
from collections.abc import Callable
from typing import TextIO

from acdm.kinematics.kernels import backend, warm

__all__ = ["WAITING_COMMANDS", "compile_all", "groups", "prepare"]

#: Commands that wait for the compile rather than run on the numpy kernels.
WAITING_COMMANDS = frozenset({"design"})
POLL = 0.25


def groups() -> tuple[warm.Group, ...]:
    """Every kernel group (compiled in parallel, one process each)."""
    from acdm.collision.kernel_group import GROUP as COLLISION_GROUP
    from acdm.ik.kernels import GROUP as IK_GROUP

    return (warm.GROUP, IK_GROUP, COLLISION_GROUP)


def _seconds(x: float) -> str:
    return f"{max(1, round(x))} s"


def _so_far(p: warm.Progress) -> str:
    if p.elapsed <= p.expected:
        return f"{_seconds(p.elapsed)} of about {_seconds(p.expected)}"
    return f"{_seconds(p.elapsed)} so far, about {_seconds(p.expected)} on an idle machine"


def prepare(command: str, err: TextIO) -> Callable[[], None] | None:
    """Before ``command`` runs: choose the kernels (see the module docstring). Returns
    what to call when the command has finished (``None`` when nothing is to be said)."""
    if os.environ.get("ACDM_KERNELS", "").strip().lower() in ("numpy", "numba"):
        return None
    if importlib.util.find_spec("numba") is None:
        return None
    every = groups()
    if warm.is_compiled(every):
        return None
    before = warm.progress(every)
    try:
        now = warm.start(every)
    except OSError as exc:  # no cache directory we may write: compile in the foreground
        err.write(f"compiling the kernels once, about {_seconds(before.expected)} "
                  f"(cannot start it in the background: {exc})\n")
        return None
    if before.running:
        err.write(f"the kernels are compiling in the background ({now.done} of {now.total} "
                  f"groups ready, {_so_far(now)}); this command uses the numpy kernels\n")
    else:
        err.write(f"compiling the kernels once, about {_seconds(now.expected)}, in "
                  f"{now.total - now.done} background processes; until they are ready "
                  "acdm answers with its numpy kernels (the same results)\n")
    err.flush()
    if command in WAITING_COMMANDS:
        _wait(every, err)
        return None
    backend.select("numpy")

    def finish() -> None:
        p = warm.progress(every)
        if p.done < p.total:
            state = "compiling" if p.running else "stopped before it finished"
            err.write(f"(kernels {state}: {p.done} of {p.total} groups ready after "
                      f"{_seconds(p.elapsed)}; later commands use them once all are)\n")

    return finish


def compile_all(err: TextIO) -> None:
    """Compile every kernel group now (in parallel background processes, waited for,
    progress on ``err``) unless they are compiled: what a test run or a docs build does
    first, so that the commands it runs print no first-run notice."""
    every = groups()
    if importlib.util.find_spec("numba") is None or warm.is_compiled(every):
        return
    warm.start(every)
    _wait(every, err)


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
