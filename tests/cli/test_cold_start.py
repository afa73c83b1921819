"""The first command after installing: a one-shot command (``fk``, ``ik`` of one target,
…) answers with the numpy kernels and says nothing; one that samples says the kernels
are not built in one line (naming ``acdm warm-up``), answers with the numpy kernels and
leaves nothing running; ``acdm warm-up --background`` starts the compile because the
user asked.

The subprocess gets an empty NUMBA_CACHE_DIR, so nothing compiled is found (numba
uses that directory, not a cache next to the source: tests/kinematics/kernels/
test_warm.py checks it). How long the first commands take is a benchmark figure
(benchmarks/run.py, step cold-start), not asserted here.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from acdm.cli.kernel_notice import groups

pytest.importorskip("numba")

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ENTRY = "from acdm.cli.main import entry; entry()"


def _acdm(env: dict[str, str], *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", ENTRY, *args], env=env, capture_output=True,
                          text=True, timeout=120)


def _stop_background(cache: Path) -> None:
    """End the compile processes the command started (their ids are in its record)."""
    for state in cache.glob("acdm/*-background.json"):
        for pid in json.loads(state.read_text()).get("pids", []):
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pid), signal.SIGTERM)


def test_one_shot_commands_use_numpy_and_others_say_the_kernels_are_not_built(
        tmp_path: Path) -> None:
    cache = tmp_path / "numba-cache"
    env = {k: v for k, v in os.environ.items() if k != "ACDM_KERNELS"}
    env["NUMBA_CACHE_DIR"] = str(cache)
    # one target: the numpy kernels, faster than loading numba, and nothing to say
    first = _acdm(env, "ik", str(EXAMPLES / "paper-6dof.yaml"), "--xyz", "300 100 900",
                  "--rpy", "0 1.2 0.4", "--format", "json")
    assert first.returncode == 0, first.stderr
    assert first.stderr == ""
    data = json.loads(first.stdout)
    assert data["success"] and data["reason"] == "converged"
    pose, target = np.array(data["pose"]), np.array(data["target"])
    assert np.linalg.norm(pose[:3, 3] - target[:3, 3]) <= 1e-6
    assert np.abs(pose[:3, :3] - target[:3, :3]).max() <= 1e-6
    assert not list(cache.glob("acdm/*-background.json")), "a compile was started unasked"
    # sampling the joint space: the kernels would help, so the command says they are not
    # built, answers with numpy and starts nothing
    second = _acdm(env, "workspace", str(EXAMPLES / "paper-6dof.yaml"), "--samples",
                   "2000", "--format", "json")
    assert second.returncode == 0, second.stderr
    notice = second.stderr.splitlines()
    assert notice[0].startswith("the compiled kernels are not built yet")
    assert "numpy kernels" in notice[0] and "`acdm warm-up`" in notice[0]
    assert not list(cache.glob("acdm/*-background.json")), "a compile was started unasked"


def test_warm_up_in_the_background_is_started_when_asked(tmp_path: Path) -> None:
    cache = tmp_path / "numba-cache"
    env = {k: v for k, v in os.environ.items() if k != "ACDM_KERNELS"}
    env["NUMBA_CACHE_DIR"] = str(cache)
    try:
        started = _acdm(env, "warm-up", "--background", "--format", "json")
        assert started.returncode == 0, started.stderr
        data = json.loads(started.stdout)
        assert data["background"] and data["groups"] == len(groups())  # ik-closed: 4
        state = list(cache.glob("acdm/*-background.json"))
        assert len(state) == 1 and json.loads(state[0].read_text())["pids"]
        # a command meanwhile says how far the compile is, or nothing once it is done
        later = _acdm(env, "workspace", str(EXAMPLES / "paper-6dof.yaml"), "--samples",
                      "2000", "--format", "json")
        assert later.returncode == 0, later.stderr
        if later.stderr:
            assert later.stderr.startswith("the kernels are compiling in the background")
        else:
            assert _all_compiled(cache)
    finally:
        _stop_background(cache)


def _all_compiled(cache: Path) -> bool:
    """Whether the records of every kernel group exist for this cache directory."""
    code = ("from acdm.cli.kernel_notice import groups; from acdm.kinematics.kernels import "
            "warm; print(warm.is_compiled(groups()))")
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, timeout=60, check=True)
    return out.stdout.strip() == "True"


def test_loading_the_commands_compiles_nothing() -> None:
    """Loading every command (``fk``'s collision options included) imports no numba: a
    kernel module imported before the kernels are chosen would compile in the
    foreground, silently (what made a first ``acdm fk`` take 50 s on a busy machine)."""
    code = ("import sys; from acdm.cli.main import build_parser; build_parser(None); "
            "print(sorted(m for m in sys.modules if m.split('.')[0] == 'numba'))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=60, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_a_chosen_kernel_set_is_used_without_a_notice(tmp_path: Path) -> None:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path), ACDM_KERNELS="numpy")
    out = _acdm(env, "fk", str(EXAMPLES / "paper-6dof.yaml"), "--q", "0 0 0 0 0 0")
    assert out.returncode == 0 and out.stderr == "", out.stderr
    assert not list(tmp_path.glob("acdm/*-background.json"))
