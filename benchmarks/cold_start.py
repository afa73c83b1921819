"""The first commands after installing acdm (issue 15, point 5): step ``cold-start``.

A fresh install has nothing in numba's cache. This step gives every command an empty
``NUMBA_CACHE_DIR`` (a new temporary directory) and times, wall clock, as a user
would see them: the first ``acdm ik`` (the kernels are not built: it says so and
answers with the numpy kernels, :mod:`acdm.cli.kernel_notice`), the first ``acdm fk``
right after it, ``acdm warm-up`` (the compile of every kernel group, in parallel
processes, at most one per core, waited for), and then ``acdm ik`` again (the compiled
kernels loaded from the cache). Anything still running at the end is stopped.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from report import Row

ROBOT = Path(__file__).resolve().parents[1] / "examples" / "paper-6dof.yaml"
IK = ["ik", str(ROBOT), "--xyz", "300 100 900", "--rpy", "0 1.2 0.4"]
FK = ["fk", str(ROBOT), "--q", "0 0.2 1.5 0 0 0"]
WAIT = 600.0
LIMIT = 5.0  # s: the target for the first ik and fk


def _script() -> list[str]:
    found = shutil.which("acdm") or str(Path(sys.executable).with_name("acdm"))
    if Path(found).exists():
        return [found]
    return [sys.executable, "-c", "from acdm.cli.main import entry; entry()"]


def _run(env: dict[str, str], args: list[str]) -> tuple[float, str]:
    t0 = time.perf_counter()
    out = subprocess.run(_script() + args, env=env, capture_output=True, text=True,
                         check=True, timeout=WAIT)
    return time.perf_counter() - t0, out.stderr.strip().splitlines()[0] if out.stderr else ""


def _compiled(env: dict[str, str]) -> bool:
    code = ("from acdm.cli.kernel_notice import groups; from acdm.kinematics.kernels import "
            "warm; print(warm.is_compiled(groups()))")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True)
    return out.stdout.strip() == "True"


def _stop(cache: Path) -> None:
    for state in cache.glob("acdm/*-background.json"):
        for pid in json.loads(state.read_text()).get("pids", []):
            with contextlib.suppress(ProcessLookupError):
                os.kill(int(pid), signal.SIGTERM)


def cold_start_rows() -> list[Row]:
    """Rows: first ``acdm ik``, first ``acdm fk``, the background compile, a warm ik."""
    with tempfile.TemporaryDirectory(prefix="acdm-cold-") as tmp:
        cache = Path(tmp)
        env = {k: v for k, v in os.environ.items() if k != "ACDM_KERNELS"}
        env["NUMBA_CACHE_DIR"] = str(cache)
        load0 = os.getloadavg()[0]
        try:
            t_ik, notice = _run(env, IK)
            t_fk, fk_notice = _run(env, FK)
            t_compile, _ = _run(env, ["warm-up"])
            finished = _compiled(env)
            t_warm, warm_notice = _run(env, IK)
        finally:
            _stop(cache)
    load = (f"load average {load0:.1f} at the start of the step, "
            f"{os.getloadavg()[0]:.1f} at its end (2 cores)")
    return [
        Row("cold start: first `acdm ik` with an empty numba cache (wall)", f"{t_ik:.2f} s",
            "—", None, f"≤ {LIMIT:g} s", t_ik <= LIMIT,
            f"stderr's first line: “{notice}”; {load}"),
        Row("cold start: first `acdm fk` right after it (wall)",
            f"{t_fk:.2f} s", "—", None, f"≤ {LIMIT:g} s", t_fk <= LIMIT,
            f"stderr's first line: “{fk_notice}”"),
        Row("cold start: `acdm warm-up`, the compile of every kernel group (wall)",
            f"{t_compile:.1f} s" if finished else f"> {WAIT:g} s", "—", None, "—", None,
            "the kernel groups in at most one process per core (kinematics first)"),
        Row("cold start: `acdm ik` once the kernels are compiled (wall)", f"{t_warm:.2f} s",
            "—", None, "—", None,
            f"stderr: “{warm_notice}”" if warm_notice else "nothing on stderr"),
    ]
