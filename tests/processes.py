"""Processes that tests start, and their end: none outlives its test or the suite.

A test that starts a command (``acdm serve``, a Dask worker) starts it with
:func:`started`: in a session of its own, so that stopping it reaches every process it
forked (the server's workers too), and stopped at the end of the ``with`` block however
the test ended — first politely (SIGINT, as a user's Ctrl+C), then by SIGKILL to the
whole group. :func:`stop_all` ends whatever is still running; the suite's conftest calls
it when the session finishes.
"""

from __future__ import annotations

import os
import signal
import subprocess
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager, suppress
from typing import Any

_RUNNING: set[subprocess.Popen[Any]] = set()


def stop(proc: subprocess.Popen[Any], grace: float = 15.0) -> int:
    """End ``proc`` and its process group: SIGINT, up to ``grace`` seconds to exit, then
    SIGKILL; returns the exit code of the first signal's outcome (negative if killed)."""
    if proc.poll() is None:
        with suppress(ProcessLookupError):
            proc.send_signal(signal.SIGINT)
        deadline = time.monotonic() + grace
        while proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
    code = proc.poll()
    with suppress(ProcessLookupError, PermissionError):  # what it forked, and itself
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    _RUNNING.discard(proc)
    return proc.returncode if code is None else code


@contextmanager
def started(cmd: Sequence[str], **kwargs: Any) -> Iterator[subprocess.Popen[Any]]:
    """Run ``cmd`` (keyword arguments as :class:`subprocess.Popen`'s) in a new session
    for the duration of the block; it and everything it forked end with the block."""
    proc: subprocess.Popen[Any] = subprocess.Popen(list(cmd), start_new_session=True,
                                                   **kwargs)
    _RUNNING.add(proc)
    try:
        yield proc
    finally:
        stop(proc)


def stop_all() -> None:
    """End every process :func:`started` began that is still running."""
    for proc in list(_RUNNING):
        stop(proc, grace=2.0)
