"""Knowing whether the kernels are compiled (acdm.kinematics.kernels.warm), and numba
writing its cache where NUMBA_CACHE_DIR says (what the cold-start measurements rely
on: with it set, a cache next to the source is not used)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from acdm.kinematics.kernels import warm


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    return tmp_path


def test_a_group_is_compiled_when_its_record_and_cache_files_exist(cache: Path) -> None:
    group = warm.Group("test", ("acdm.kinematics.kernels.trig",), 1.0)
    assert warm.cache_root() == cache / "acdm"
    assert not warm.is_compiled([group])
    assert warm.progress([group]) == warm.Progress(0, 1, False, 0.0, 1.0)
    index = cache / "trig.cos_sin-1.py311.nbi"
    index.write_bytes(b"")
    record = cache / "acdm" / f"{warm.fingerprint()}-test.json"
    record.parent.mkdir()
    record.write_text(json.dumps({"files": [str(index)], "seconds": 0.1}))
    assert warm.is_compiled([group])
    index.unlink()  # numba's cache cleared: no longer compiled
    assert not warm.is_compiled([group])


def test_the_fingerprint_follows_the_cache_directory(cache: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    here = warm.fingerprint()
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache / "other"))
    assert warm.fingerprint() != here


def test_a_dead_background_compile_is_not_running(cache: Path) -> None:
    group = warm.Group("test", ("acdm.kinematics.kernels.trig",), 1.0)
    state = cache / "acdm" / f"{warm.fingerprint()}-background.json"
    state.parent.mkdir()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    state.write_text(json.dumps({"pids": [int(dead)], "started": 0.0}))
    assert not warm.progress([group]).running


def test_numba_writes_its_cache_under_numba_cache_dir_not_next_to_the_source(
        tmp_path: Path) -> None:
    pytest.importorskip("numba")
    source = tmp_path / "src"
    source.mkdir()
    (source / "tiny.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef f(x):\n    return x + 1\n")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(source))
    subprocess.run([sys.executable, "-c", "import tiny; assert tiny.f(1) == 2"], env=env,
                   check=True, cwd=source)
    assert list((tmp_path / "cache").rglob("tiny.f-*.nbi"))
    assert not list(source.rglob("*.nbi"))


def test_an_ended_child_not_yet_reaped_is_not_alive() -> None:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    try:
        for _ in range(200):  # until it has ended (a zombie: not waited for yet)
            if warm._alive(proc.pid) is False:
                break
            time.sleep(0.05)
        assert not warm._alive(proc.pid)
    finally:
        proc.wait()


def test_the_other_groups_wait_for_the_kinematics_group(cache: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    started: list[list[str]] = []

    class Fake:
        def __init__(self, cmd: list[str], **_: object) -> None:
            started.append(cmd)
            self.pid = 1000 + len(started)

    monkeypatch.setattr(warm.subprocess, "Popen", Fake)
    monkeypatch.setattr(warm, "workers", lambda: 2)
    other = warm.Group("other", ("acdm.kinematics.kernels.trig",), 1.0)
    third = warm.Group("third", ("acdm.kinematics.kernels.layout",), 5.0)
    warm.start([other, warm.GROUP, third])
    # two cores: two processes; the first compiles the kinematics group, then both take
    # the other groups, the longest first; the second waits for pid 1001 before that
    units = [warm._spec(third), warm._spec(other)]
    assert [cmd[3:] for cmd in started] == [["0", warm._spec(warm.GROUP), *units],
                                            ["1001", *units]]
    warm.wait_for(0)  # nothing to wait for: returns at once


def test_a_compile_process_skips_the_chains_another_has_taken(cache: Path) -> None:
    taken = warm.Group("taken", ("acdm.kinematics.kernels.layout",), 1.0)
    free = warm.Group("free", ("acdm.kinematics.kernels.layout",), 1.0)
    later = warm.Group("later", ("acdm.kinematics.kernels.layout",), 1.0, after="free")
    cache.joinpath("acdm").mkdir()
    assert warm._claim("taken")  # another process's
    assert warm.main(["0", warm._spec(taken), f"{warm._spec(free)};{warm._spec(later)}"]) == 0
    assert warm.is_compiled([free, later]) and not warm.is_compiled([taken])
    assert not warm._claim("free")  # taken by the run above


def test_one_core_compiles_every_group_in_one_process(cache: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    groups = [warm.GROUP, warm.Group("a", ("x",), 3.0), warm.Group("b", ("y",), 9.0)]
    assert [[g.name for g in p] for p in warm.plan(groups, 1)] == [["kinematics", "b", "a"]]
    monkeypatch.setattr(warm, "workers", lambda: 1)
    assert warm.expected(groups) == pytest.approx(warm.GROUP.seconds + 12.0)


def test_a_group_runs_after_the_group_it_names_in_the_same_process(cache: Path) -> None:
    first = warm.Group("first", ("x",), 2.0)
    later = warm.Group("later", ("y",), 1.0, after="first")
    big = warm.Group("big", ("z",), 2.5)
    for order in ([later, big, first, warm.GROUP], [warm.GROUP, first, later, big]):
        plan = [[g.name for g in p] for p in warm.plan(order, 2)]
        assert sorted(plan) == [["first", "later"], ["kinematics", "big"]] or sorted(plan) == [
            ["big"], ["kinematics", "first", "later"]]
        assert any(p[-2:] == ["first", "later"] for p in plan)
    # without the group it names, it is placed like any other
    assert warm.plan([later], 4) == [[later]]
    # many cores: no more processes than chains (the kinematics group in the first)
    assert len(warm.plan([warm.GROUP, first, later, big], 8)) == 2


def test_a_group_spec_round_trips() -> None:
    group = warm.Group("ik", ("acdm.a", "acdm.b"), 18.5)
    assert warm._parse(warm._spec(group)) == group


def test_ended_compile_processes_are_reaped(cache: Path) -> None:
    group = warm.Group("test", ("acdm.kinematics.kernels.trig",), 1.0)
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    state = cache / "acdm" / f"{warm.fingerprint()}-background.json"
    state.parent.mkdir()
    state.write_text(json.dumps({"pids": [proc.pid, 1], "started": 0.0}))  # 1: not ours
    for _ in range(200):  # until it has ended (a zombie until reaped)
        if not warm._alive(proc.pid):
            break
        time.sleep(0.05)
    warm.reap([group])
    with pytest.raises(ChildProcessError):  # reaped: no such child any more
        os.waitpid(proc.pid, os.WNOHANG)
    proc.returncode = 0  # (for Popen's own bookkeeping)
