"""Compiling the kernels once, ahead of their first use, in parallel processes.

numba compiles a kernel the first time its module is imported after installing acdm
(``cache=True``, see :mod:`acdm.kinematics.kernels.jit`) and loads it from its cache
later (about 1 s). Compiling all of acdm's kernels took, before → after issue 31
(2026-12-25, a 2-core machine at load 4–13; CPU time of the compile itself in one
process, numba's own import left out, each group after the kinematics group):
kinematics 9.8 → 4.1 s, IK 75 → 18 s, collision 85 → 28 s, the closed forms
(``ik-closed``) 140 → 16 s; in all 310 → 66 s. As ``acdm warm-up`` runs them, one
process per group (each starting Python and numba, loading the kinematics kernels from
the cache), measured at load 4–8: 287 → 88 s of CPU (kinematics 8.9 → 8.1 s, IK 59 → 31 s,
collision 88 → 27 s, closed forms 131 → 21 s). The closed forms' group has since come to
include the quartic families (subproblems 5 and 6, :mod:`acdm.ik.kernels.quartic_kernel`,
compiled from the reference code): about 43 s in its warm-up process (all four: about
94 s) and about 37 s compiled in one process at load 2–4 (giving its helpers no
wrappers and one signature each, 2026-12-25, took 41 → 39 s and 38 → 34 s in two pairs
of runs back to back; at load 3–7 either took 48–55 s). That was the quartic code,
optimised and machine-compiled again in each of its callers: numba links a callee's
code into every caller. The IK groups' large functions are now compiled once each and
called by symbol (:mod:`acdm.ik.kernels.linked`), their small helpers have no wrappers
(two pairs of runs back to back at load 5–14, each group after the kinematics group:
IK 31–33 → 18–21 s, closed forms 55–63 → 28–32 s; the ``ik-closed`` group with the
compiled IK searches 86.5 → 45.5 s at load 6–7). What the time went
into, and what cut it: numba typed every ``inline="always"`` helper again at each of its
call sites (the collision group's GJK support function twelve times, the closed forms'
subproblems dozens of times); the helpers are now compiled once each and inlined by LLVM
instead (:func:`~acdm.kinematics.kernels.jit.jit_inline`); a compiled caller optimises
and compiles its callees' code again, so the solvers are called from one entry point
each rather than through chains of wrappers, and helpers that only kernels call get no
Python wrapper (:func:`~acdm.kinematics.kernels.jit.jit_callee`). The collision tests'
per-pair helpers stay inlined by numba, measurably faster there
(:func:`~acdm.kinematics.kernels.jit.jit_numba_inline`), but at one call site each
(numba types and lowers an inlined body again at every site; the separating-axis test
alone costs 0.7–1.2 s of CPU per copy), and the helpers only kernels call have no
Python wrappers: the collision group 27–31 → 22–23 s in its warm-up process (two pairs
of runs back to back, load 4–8; about 5 s of it LLVM's optimisation and machine code of
each compiled function with its callees linked in, the rest numba's typing and
lowering). The design search's kernel
(:mod:`acdm.design.kernel_group`) called the IK solver with other array types than the
IK group compiled it for, so the whole solver was typed and compiled a second time, on
the first ``acdm design``: 20 → 9 s of CPU compiled alone after the IK group (load 8),
4–5 s in the warm-up process after it. The warm-up's five
groups in two processes, measured with an empty ``NUMBA_CACHE_DIR`` (all processes'
CPU, ``/usr/bin/time`` with the children reaped), back to back with the four groups in
four processes before: 116–131 → 112–113 s of CPU at load 5–8, the design kernel
included (before, it compiled later, on the first design run). With the IK groups
linked and the IK searches compiled (:mod:`acdm.ik.kernels.search_1d_kernel`, about 40 s
of it), the whole warm-up took 124.5 s of CPU and 71 s wall at load 1.5, back to back
with 137 s and 84 s before that day's changes (every process's CPU, children reaped).
The searches then calling the linked subproblems 5 and 6 and error function, their
larger steps compiled once each, no array assigned to a slice (that compiles numba's
shape check with its string formatting, about 5 s), helpers compiled for plain
argument types rather than once per literal constant (:func:`~acdm.kinematics.kernels.jit.plain`),
one collision entry point and the design kernel calling the IK group's linked solver:
91.6 → 71.7 s of CPU and 72 → 58 s wall at load 3 back to back (ik-closed 40.6 → 30.3 s,
design 10.7 → 1.2 s), 100.6–112.1 → 77.3–81.6 s with the two warm-ups run at the same
time at load 5–7.
This module keeps track of which *groups* of kernel modules (a layer's kernels: the
kinematics group here, the IK and closed-form groups in :mod:`acdm.ik.kernels`, the
collision group in :mod:`acdm.collision.kernel_group`, the design search's kernel in
:mod:`acdm.design.kernel_group`) are compiled, and compiles them in at most one process
per core (:func:`plan`: the kinematics group first, whose kernels the others call, the
design group after the IK group whose solver it calls, the rest spread so that the
processes finish together; ``acdm warm-up`` waits for them, or leaves them at work with
``--background``; :mod:`acdm.cli.kernel_notice`). One process per group, as before,
paid Python's and numba's start and the load of the kinematics kernels in every one of
them (2–4 s of CPU each).

What is recorded, per group, in a small JSON file under the cache directory
(``$NUMBA_CACHE_DIR/acdm``, else ``$XDG_CACHE_HOME/acdm`` or ``~/.cache/acdm``): the
numba cache index files its entry points were written to. The file's name carries a
fingerprint of everything that makes numba's cache valid or stale: this installation
of acdm (its path), the Python version, the installed numba (its package file),
``NUMBA_CACHE_DIR``, and the size and time of every kernel source file. A group counts
as compiled when its record exists for the current fingerprint and every index file it
names still exists, so a cleared numba cache or an edited kernel is noticed. Nothing
here imports numba or a kernel module, except :func:`compile_group` (what the
background processes run).

>>> GROUP.name, len(fingerprint())
('kinematics', 16)
"""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import importlib.util
import json
import os
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TextIO

__all__ = ["GROUP", "Group", "Progress", "chains", "compile_group", "expected", "is_compiled",
           "load", "plan", "progress", "reap", "start", "stop", "workers"]

ROOT = Path(__file__).resolve().parents[2]  # the acdm package


@dataclass(frozen=True)
class Group:
    """A group of kernel modules compiled together.

    Attributes:
        name: Short name (``"kinematics"``, ``"ik"``).
        modules: Module names; importing them compiles their entry points.
        seconds: About how long compiling them takes on one core of an idle machine
            (the figure the notice shows before a first measurement exists).
        after: The group, other than the kinematics group, whose kernels these call
            (``""``: none): compiled before them in the same process when both are
            asked for, so that neither process compiles them a second time.
    """

    name: str
    modules: tuple[str, ...]
    seconds: float
    after: str = ""


#: The kinematics layer's kernels (forward kinematics, Jacobians).
GROUP = Group("kinematics", ("acdm.kinematics.kernels.fk_kernel",
                             "acdm.kinematics.kernels.jacobian_kernel"), 4.0)


@dataclass(frozen=True)
class Progress:
    """Where a background compile stands.

    Attributes:
        done: Groups compiled.
        total: Groups asked for.
        running: Whether a background process is still at work.
        elapsed: Seconds since it was started (0 when unknown).
        expected: About how long the whole compile takes, in seconds.
    """

    done: int
    total: int
    running: bool
    elapsed: float
    expected: float


def _kernel_files() -> list[Path]:
    """Every source file of a kernel group (what numba compiles)."""
    folders = [ROOT / "kinematics" / "kernels", ROOT / "ik" / "kernels"]
    return [p for f in folders for p in sorted(f.glob("*.py"))] + [
        ROOT / "collision" / name
        for name in ("kernel.py", "gjk.py", "obb.py", "segment.py", "part_kinds.py")] + [
        ROOT / "design" / "kernels.py"]


def cache_root() -> Path:
    """Where the records live (created on first write)."""
    given = os.environ.get("NUMBA_CACHE_DIR", "").strip()
    if given:
        return Path(given) / "acdm"
    base = os.environ.get("XDG_CACHE_HOME", "").strip()
    return (Path(base) if base else Path.home() / ".cache") / "acdm"


def fingerprint() -> str:
    """What numba's cache validity depends on, hashed (see the module docstring)."""
    parts = [str(ROOT), sys.version, _numba_stamp(),
             os.environ.get("NUMBA_CACHE_DIR", "")]
    for path in _kernel_files():
        st = path.stat()
        parts.append(f"{path.name}:{st.st_size}:{st.st_mtime_ns}")
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()[:16]


def _numba_stamp() -> str:
    """The installed numba, by its package file's place, size and time: another release
    rewrites it. (``importlib.metadata.version`` would cost 30–100 ms of CPU per command,
    the email parser it imports included.)"""
    spec = importlib.util.find_spec("numba")
    if spec is None or spec.origin is None:
        return "-"
    try:
        st = os.stat(spec.origin)
    except OSError:
        return "-"
    return f"{spec.origin}:{st.st_size}:{st.st_mtime_ns}"


def _record(group: Group, key: str) -> Path:
    return cache_root() / f"{key}-{group.name}.json"


def _state(key: str) -> Path:
    return cache_root() / f"{key}-background.json"


def _read(path: Path) -> dict[str, object] | None:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def is_compiled(groups: Sequence[Group], key: str | None = None) -> bool:
    """Whether every group's kernels are in numba's cache (see the module docstring)."""
    key = fingerprint() if key is None else key
    for group in groups:
        data = _read(_record(group, key))
        if data is None:
            return False
        files = data.get("files")
        if not isinstance(files, list) or not all(Path(str(f)).exists() for f in files):
            return False
    return True


def _alive(pid: int) -> bool:
    """Whether process ``pid`` runs (an ended child its parent has not reaped yet, a
    zombie, does not)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # pragma: no cover - someone else's process
        return True
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            return f.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):  # no /proc (macOS): as os.kill says
        return True


def progress(groups: Sequence[Group]) -> Progress:
    """Where the compile of ``groups`` stands (``running`` False when none is under
    way: never started, finished, or its processes died)."""
    key = fingerprint()
    done = sum(is_compiled([g], key) for g in groups)
    state = _read(_state(key)) or {}
    pids = [int(p) for p in state.get("pids", []) if isinstance(p, int)]  # type: ignore[attr-defined]
    started = state.get("started")
    elapsed = time.time() - float(started) if isinstance(started, int | float) else 0.0
    running = done < len(groups) and any(_alive(p) for p in pids)
    return Progress(done, len(groups), running, max(elapsed, 0.0), expected(groups))


def _estimate(group: Group) -> float:
    """The group's last measured compile time, else its nominal figure."""
    seconds = (_read(cache_root() / f"last-{group.name}.json") or {}).get("seconds")
    return float(seconds) if isinstance(seconds, int | float) else group.seconds


def workers() -> int:
    """How many compile processes run at once: the cores this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def chains(groups: Sequence[Group]) -> list[list[Group]]:
    """The groups other than the kinematics group as chains compiled one after the other
    in one process: a group after the one it names in ``after`` (when that is among
    them), the others each on its own; the longest chain first (by :func:`_estimate`).

    >>> a, b = Group("a", (), 9.0), Group("b", (), 5.0, after="a")
    >>> [[g.name for g in c] for c in chains([b, GROUP, Group("c", (), 6.0), a])]
    [['a', 'b'], ['c']]
    """
    names = {g.name for g in groups}
    out: dict[str, list[Group]] = {}
    root: dict[str, str] = {}
    pending = [g for g in groups if g.name != GROUP.name]
    while pending:  # each group joins the chain of the group it comes after
        later = []
        for g in pending:
            if g.after in names and g.after != GROUP.name and g.after not in root:
                later.append(g)  # that group is not placed yet
                continue
            top = root.get(g.after, g.name)
            root[g.name] = top
            out.setdefault(top, []).append(g)
        if len(later) == len(pending):  # a cycle of ``after``: each on its own
            for g in later:
                root[g.name] = g.name
                out.setdefault(g.name, []).append(g)
            later = []
        pending = later
    return sorted(out.values(), key=lambda c: -sum(_estimate(g) for g in c))


def plan(groups: Sequence[Group], processes: int) -> list[list[Group]]:
    """Which groups each of at most ``processes`` compile processes compiles, in order,
    as :func:`start`'s processes share them out when the estimates (:func:`_estimate`)
    hold: the kinematics group first in the first process (the others wait for it:
    they call its kernels), then each of the :func:`chains`, longest first, to the
    process that is free first. Fewer processes than groups save each one's start
    (Python, numba, the kinematics kernels loaded from the cache: 2–4 s of CPU each,
    issue 31); more than the cores would only share them.

    >>> a, b = Group("a", (), 9.0), Group("b", (), 5.0, after="a")
    >>> [[g.name for g in p] for p in plan([GROUP, a, b, Group("c", (), 6.0)], 2)]
    [['kinematics', 'a', 'b'], ['c']]
    """
    first = [g for g in groups if g.name == GROUP.name]
    start = sum(_estimate(g) for g in first)
    out: list[list[Group]] = [list(first)] + [[] for _ in range(max(1, processes) - 1)]
    load = [start] * len(out)  # the others start once the kinematics group is done
    for chain in chains(groups):
        i = min(range(len(out)), key=lambda k: (load[k], k))
        out[i].extend(chain)
        load[i] += sum(_estimate(g) for g in chain)
    return [p for p in out if p]


def expected(groups: Sequence[Group]) -> float:
    """About how long compiling ``groups`` takes, in seconds, as :func:`start` runs
    them (:func:`plan`): the kinematics group, then the busiest process's groups."""
    first = sum(_estimate(g) for g in groups if g.name == GROUP.name)
    return first + max((sum(_estimate(g) for g in p if g.name != GROUP.name)
                        for p in plan(groups, workers())), default=0.0)


def start(groups: Sequence[Group]) -> Progress:
    """Start the compile of the groups not compiled yet (nothing when a compile is
    already under way) in at most one process per core, and return the progress.

    The first process compiles the kinematics group; then every process takes the next
    of the :func:`chains` no process has taken yet (a claim file each), longest first,
    so the processes finish about together even when the estimates are off (:func:`plan`
    is what that gives when they hold). The processes outlive the caller (their own
    session, output to a log file next to the records)."""
    now = progress(groups)
    if now.running or now.done == now.total:
        return now
    key = fingerprint()
    root = cache_root()
    root.mkdir(parents=True, exist_ok=True)
    for claim in root.glob(f"{key}-claim-*"):  # of an earlier compile, ended
        with contextlib.suppress(OSError):
            claim.unlink()
    pids = []
    env = dict(os.environ)
    env.pop("ACDM_KERNELS", None)
    todo = [g for g in groups if not is_compiled([g], key)]
    units = [";".join(_spec(g) for g in c) for c in chains(todo)]
    first = [_spec(g) for g in todo if g.name == GROUP.name]
    # Every other group's kernels call the kinematics kernels: the other processes wait
    # for the first one's compile of them (its pid passed on), so that none compiles
    # them a second time.
    after = 0
    with open(root / f"{key}-background.log", "a", encoding="utf-8") as log:
        for k in range(len(plan(todo, workers()))):
            cmd = [sys.executable, "-m", "acdm.kinematics.kernels.warm", str(after),
                   *(first if k == 0 else []), *units]
            proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                    env=env, start_new_session=True, close_fds=True)
            pids.append(proc.pid)
            if k == 0 and first:
                after = proc.pid
    _write(_state(key), {"pids": pids, "started": time.time()})
    return progress(groups)


def _claim(unit: str) -> bool:
    """Take the chain whose first group is ``unit`` for this process (False: another
    process has)."""
    path = cache_root() / f"{fingerprint()}-claim-{unit}"
    try:
        os.close(os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY))
    except FileExistsError:
        return False
    return True


def _spec(group: Group) -> str:
    """A group as one command-line argument: ``NAME=SECONDS=MODULE,MODULE...``."""
    return f"{group.name}={group.seconds}={','.join(group.modules)}"


def _parse(spec: str) -> Group:
    name, seconds, modules = spec.split("=", 2)
    return Group(name, tuple(m for m in modules.split(",") if m), float(seconds))


def stop(groups: Sequence[Group]) -> None:
    """End the compile processes :func:`start` began (each in a session of its own, so
    its whole group), e.g. when the command waiting for them is interrupted."""
    import signal

    state = _read(_state(fingerprint())) or {}
    for pid in state.get("pids", []):  # type: ignore[attr-defined]
        if isinstance(pid, int) and _alive(pid):
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.killpg(pid, signal.SIGTERM)


def reap(groups: Sequence[Group]) -> None:
    """Collect the compile processes this process started that have ended (so none is
    left a zombie, and their CPU time counts as this process's children's, as
    ``/usr/bin/time`` reports it); the others are left alone."""
    state = _read(_state(fingerprint())) or {}
    for pid in state.get("pids", []):  # type: ignore[attr-defined]
        if isinstance(pid, int):
            with contextlib.suppress(ChildProcessError, OSError):  # not ours, or reaped
                os.waitpid(pid, os.WNOHANG)


def _write(path: Path, data: dict[str, object]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data), encoding="utf-8")
    os.replace(tmp, path)  # atomic: a reader sees the old record or the new one


def compile_group(group: Group) -> float:
    """Import the group's modules here (compiling what numba's cache lacks), record the
    cache files of their entry points, and return the seconds it took (CPU time: what
    it takes on an idle machine, whatever else runs)."""
    t0 = time.process_time()
    files: list[str] = []
    for name in group.modules:
        module = importlib.import_module(name)
        for value in vars(module).values():
            with contextlib.suppress(AttributeError):  # not a dispatcher, or no cache
                if value.signatures and value.py_func.__module__ == name:
                    files.append(value._cache._cache_file._index_path)
    seconds = time.process_time() - t0
    _write(_record(group, fingerprint()), {"files": sorted(set(files)), "seconds": seconds})
    if seconds > 1.0:  # a compile, not a load from the cache: remember how long it took
        _write(cache_root() / f"last-{group.name}.json", {"seconds": seconds})
    return seconds


def load(group: Group, err: TextIO | None = None) -> None:
    """Import the group's modules in this process; when they are not known to be
    compiled, say so first in one line on ``err`` (standard error by default) and
    record them afterwards (:func:`compile_group`)."""
    if is_compiled([group]):
        for name in group.modules:
            importlib.import_module(name)
        return
    stream = sys.stderr if err is None else err
    with contextlib.suppress(OSError, ValueError):  # a closed or missing stream
        stream.write(f"acdm: compiling the {group.name} kernels once, about "
                     f"{max(1, round(expected([group])))} s (later runs load them from "
                     "numba's cache)\n")
        stream.flush()
    try:
        compile_group(group)
    except OSError:  # no cache directory we may write: compiled, just not recorded
        for name in group.modules:
            importlib.import_module(name)


def wait_for(pid: int, limit: float = 600.0) -> None:
    """Wait until the kinematics group is compiled, its compiling process ``pid`` (0:
    none) has ended, or ``limit`` seconds have passed."""
    end = time.monotonic() + limit
    while pid > 0 and _alive(pid) and not is_compiled([GROUP]) and time.monotonic() < end:
        time.sleep(0.1)


def main(argv: list[str] | None = None) -> int:
    """``python -m acdm.kinematics.kernels.warm AFTER CHAIN...``, a chain being groups
    ``NAME=SECONDS=MODULE,...`` joined by ``;``: compile every chain no other process
    has taken (what :func:`start` runs), the kinematics group's at once, the others
    once process ``AFTER`` (``0``: none), the kinematics group's compile, has
    finished."""
    args = sys.argv[1:] if argv is None else argv
    waited = False
    for unit in args[1:]:
        chain = [_parse(spec) for spec in unit.split(";")]
        if chain[0].name != GROUP.name and not waited:
            wait_for(int(args[0]))
            waited = True
        if not _claim(chain[0].name):
            continue
        for group in chain:
            seconds = compile_group(group)
            print(f"compiled the {group.name} kernels in {seconds:.1f} s", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
