"""Sharing a batch between threads."""

from __future__ import annotations

import threading

import pytest

from acdm.kinematics.kernels.threads import available_threads, run_chunks


def test_every_chunk_once_on_several_threads() -> None:
    seen: list[tuple[int, int]] = []
    names: set[str] = set()
    lock = threading.Lock()

    def work(a: int, b: int) -> bool:
        with lock:
            seen.append((a, b))
            names.add(threading.current_thread().name)
        return True

    assert run_chunks(work, 1003, 10, threads=3)
    assert sorted(seen) == [(k, min(1003, k + 10)) for k in range(0, 1003, 10)]
    assert len(names) >= 1


def test_a_false_chunk_and_an_error_reach_the_caller() -> None:
    assert not run_chunks(lambda a, b: a != 40, 100, 10, threads=2)

    def boom(a: int, b: int) -> bool:
        if a == 50:
            raise ValueError("chunk 50")
        return True

    with pytest.raises(ValueError, match="chunk 50"):
        run_chunks(boom, 100, 10, threads=2)


def test_thread_count_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ACDM_THREADS", "3")
    assert available_threads() == 3
    monkeypatch.setenv("ACDM_THREADS", "zero")
    assert available_threads() >= 1
