"""What the fuzz tests share: their size, a time limit per example, hostile values.

The fuzz tests run a modest number of examples in CI (a few seconds each). A longer
run is opt-in: ``ACDM_FUZZ_SCALE=20 python -m pytest tests/fuzz tests/algebra/test_fuzz.py``
multiplies every fuzz test's number of examples.
"""

from __future__ import annotations

import contextlib
import math
import os
import signal
from collections.abc import Callable, Iterator
from typing import Any, TypeVar

from hypothesis import HealthCheck, settings

__all__ = ["HOSTILE_TEXT", "HOSTILE_VALUES", "SCALE", "fuzz", "time_limit"]

#: Multiplies the number of examples of every fuzz test (environment ACDM_FUZZ_SCALE).
SCALE = max(0.01, float(os.environ.get("ACDM_FUZZ_SCALE", "1") or 1))
#: Most seconds one example may take (CPU of a loaded 2-core machine included).
EXAMPLE_SECONDS = 20.0


_Test = TypeVar("_Test", bound=Callable[..., Any])


def fuzz(examples: int) -> Callable[[_Test], _Test]:
    """Hypothesis settings for a fuzz test of ``examples`` examples (times :data:`SCALE`)."""
    return settings(max_examples=max(1, int(examples * SCALE)), deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much,
                                           HealthCheck.data_too_large],
                    database=None)


class TookTooLong(AssertionError):
    """An example ran past :data:`EXAMPLE_SECONDS`: input that stalls a command."""


@contextlib.contextmanager
def time_limit(seconds: float = EXAMPLE_SECONDS) -> Iterator[None]:
    """Fail (:class:`TookTooLong`) when the block runs longer than ``seconds`` (wall
    clock, POSIX timers; on platforms without them the block runs unbounded)."""
    if not hasattr(signal, "setitimer"):  # pragma: no cover - Windows
        yield
        return

    def expired(*_: Any) -> None:
        raise TookTooLong(f"took longer than {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


#: Values that have broken readers: huge, tiny, non-finite, wrong types, long text.
HOSTILE_VALUES: list[Any] = [
    1e308, -1e308, 1e29, 1e31, 5e-324, 0, -1, 10**400, math.pi, True, None, "", "x" * 300,
    "pi/0", "1e999", "nan", "inf", "9" * 5000, [], {}, [1e308, 0, 1], [0, 0], [[[[[]]]]],
    {"a": {"b": {"c": {}}}}, "R1 · R1", "../../etc/passwd", "/proc/self/environ",
    "\x00", "\u202e", "90 deg", "-2*pi", [None, None, None], ["a", "b", "c"],
]
#: Text pieces to splice into files.
HOSTILE_TEXT: list[str] = [
    "1e308", "-1e308", ".nan", ".inf", "null", "[]", "{}", "*a", "&a", "<<",
    "!!python/object:os.system", "!!binary", "'", '"', "\t", "\n", ":", "- ", "{", "[",
    "]", "}", "#", "\x00", "\x07",
    "x" * 300, "9" * 400, "../../etc/passwd", "/proc/self/environ", "pi/0", "1e-320", "é",
    "\ufeff", "R1 · R1", ",", "&", "<", ">", "<!ENTITY x 'y'>", "<robot>", "</link>",
]
