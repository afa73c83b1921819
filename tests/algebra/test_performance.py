"""Linear-time parsing of long flat expressions (megabytes of text)."""

from __future__ import annotations

import gc
import time

from acdm.algebra import Serial, parse


def padded_chain(count: int) -> str:
    """``count`` serial terms, ten per line, each line padded with a comment (~24 B/term)."""
    lines = []
    for first in range(1, count + 1, 10):
        terms = " · ".join(f"R{i}" for i in range(first, min(first + 10, count + 1)))
        more = " ·" if first + 10 <= count else ""
        lines.append(f"    {terms}{more}      # {'padding ' * 17}")
    return "\n".join(lines)


def best_time(text: str, runs: int) -> tuple[float, Serial]:
    """Best CPU time of this process (not wall time: other jobs on a shared CI machine
    must not make the linearity check flaky), with the garbage collector paused."""
    best = float("inf")
    for _ in range(runs):
        gc.collect()
        gc.disable()
        try:
            start = time.process_time()
            expr = parse(text)
            best = min(best, time.process_time() - start)
        finally:
            gc.enable()
    assert isinstance(expr, Serial)
    return best, expr


def test_one_megabyte_chain_parses_in_linear_time() -> None:
    small, large = padded_chain(5_000), padded_chain(50_000)
    assert len(large) > 1_000_000
    t_small, _ = best_time(small, 3)
    t_large, expr = best_time(large, 2)
    assert len(expr.items) == 50_000
    assert [t.position for t in expr.terms()] == list(range(1, 50_001))
    assert t_large < 8.0  # about 1.5 s on a laptop; generous for loaded CI machines
    assert t_large / t_small < 20


def test_unpadded_chain_of_50000_terms() -> None:
    text = " · ".join(f"R{i}" for i in range(1, 50_001))
    start = time.process_time()
    expr = parse(text)
    assert time.process_time() - start < 8.0
    assert len(expr.terms()) == 50_000
    assert parse(str(expr)) == expr
