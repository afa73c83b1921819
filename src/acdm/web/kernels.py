"""Which kernels the server's computations run on, and the compile behind them.

A cold numba cache takes about a minute of CPU to fill; a first request must not wait
for it (it would run past the time limit). So ``acdm serve`` starts the compile in
background processes (:func:`start_compile`, :mod:`acdm.kinematics.kernels.warm`) and
serves at once: until the kernels are compiled, every worker answers with the numpy
kernels (the same numbers; only large batches are slower) and the scene's collision
check, which has compiled kernels only, is skipped (:func:`collisions_ready`, said in
the answer). Each worker switches to the compiled kernels at its first job after the
compile finished (:func:`choose`). :func:`status` is what ``GET /api/status`` shows
the page for its progress line.
"""

from __future__ import annotations

import importlib.util
import os
import time
from typing import Any

from acdm.kinematics.kernels import backend, warm

__all__ = ["choose", "collisions_ready", "groups", "load_compiled", "start_compile",
           "status", "stop_compile"]

#: How long a "not compiled yet" answer is trusted before the records are read again (s).
RECHECK = 1.0

_STATE: dict[str, Any] = {"ready": False, "checked": -1e9}


def groups() -> tuple[warm.Group, ...]:
    """Every kernel group: kinematics, IK and collisions."""
    from acdm.collision.kernel_group import GROUP as COLLISION_GROUP
    from acdm.ik.kernels import GROUP as IK_GROUP

    return (warm.GROUP, IK_GROUP, COLLISION_GROUP)


def _forced() -> str | None:
    wanted = os.environ.get("ACDM_KERNELS", "").strip().lower()
    return wanted if wanted in ("numba", "numpy") else None


def _numba() -> bool:
    return importlib.util.find_spec("numba") is not None


def _compiled() -> bool:
    """Whether every group is compiled (read at most every :data:`RECHECK` seconds
    until it is, then remembered)."""
    if _STATE["ready"]:
        return True
    now = time.monotonic()
    if now - _STATE["checked"] >= RECHECK:
        _STATE["checked"] = now
        _STATE["ready"] = _numba() and warm.is_compiled(groups())
    return bool(_STATE["ready"])


def start_compile() -> bool:
    """Start compiling the kernel groups not compiled yet, in background processes (none
    when numba is missing, ``ACDM_KERNELS`` forces a choice, or all are compiled);
    whether a compile is under way."""
    if _forced() is not None or not _numba() or warm.is_compiled(groups()):
        return False
    return warm.start(groups()).running


def stop_compile() -> None:
    """End the compile :func:`start_compile` began, if it still runs."""
    if _numba() and not warm.is_compiled(groups()):
        warm.stop(groups())


def choose() -> str:
    """Before a job in a worker: the compiled kernels once they are built, else numpy;
    the name of the kernels to be used. numba itself is loaded by the first kinematic
    call, not here (a job that needs no kernels, a parse, never loads it)."""
    forced = _forced()
    if forced is not None:
        return backend.active().name
    if _compiled():
        if backend.ACTIVE and backend.ACTIVE[0].name == "numpy":
            backend.ACTIVE.clear()  # the next kinematic call loads the compiled ones
        return "numba"
    if not backend.ACTIVE or backend.ACTIVE[0].name != "numpy":
        backend.select("numpy")
    return "numpy"


def load_compiled() -> str:
    """Load the compiled kernels here now if they are built (else nothing): FK, IK and
    the collision check's; the name of the kernels in use."""
    name = choose()
    if name == "numba":
        backend.active()
        for group in groups():
            warm.load(group)  # built: loaded from numba's cache
    return name


def collisions_ready() -> bool:
    """Whether the collision check may run now without compiling in the foreground."""
    if _forced() == "numba":
        return True
    return _forced() is None and _compiled()


def status() -> dict[str, Any]:
    """The kernels' state for the page: ``state`` (``ready``, ``compiling`` or
    ``numpy``: numba missing or no compile under way), groups ``done`` of ``total``,
    ``elapsed`` seconds since the compile started and about how long it takes
    (``expected``, s)."""
    if not _numba() or _forced() == "numpy":
        return {"state": "numpy", "done": 0, "total": 0, "elapsed": 0.0, "expected": 0.0}
    p = warm.progress(groups())
    state = "ready" if p.done == p.total else "compiling" if p.running else "numpy"
    return {"state": state, "done": p.done, "total": p.total,
            "elapsed": round(p.elapsed, 1) if state == "compiling" else 0.0,
            "expected": round(p.expected, 1)}
