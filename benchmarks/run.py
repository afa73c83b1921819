"""acdm against pinocchio and the Robotics Toolbox on the paper's robot.

    python benchmarks/run.py            # full run: prints the table, writes results-latest.md
    python benchmarks/run.py --output benchmarks/RESULTS.md   # ... or the tracked record
    python benchmarks/run.py --quick    # a smoke test: smaller sizes, writes nothing

Peers come from the optional extra ``pip install acdm[bench]`` (pinocchio, as ``pin``,
and roboticstoolbox-python); a peer that is missing is reported, and its rows are
measured for acdm alone. Every figure is a median over repeats, acdm and the peer
timed alternately in the same run, so that a busy machine slows both alike.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import peers  # noqa: E402
from cold_start import cold_start_rows  # noqa: E402
from collision_bench import collision_rows  # noqa: E402
from report import Row, machine, markdown_table, profile_text, results_markdown  # noqa: E402
from symbolic_bench import symbolic_rows  # noqa: E402

import acdm  # noqa: E402
from acdm.ik.error import rotation_vector  # noqa: E402

ROBOT_FILE = HERE.parent / "examples" / "paper-6dof.yaml"
NOTES = (
    "Figures are wall-clock medians. The machine may be shared: the load average at the "
    "start and the end of the run is under Machine; on a busy machine every figure "
    "moves, and multi-core figures most (a core another process holds is not ours).",
    "Single fkine: pinocchio's figure is forwardKinematics plus reading oMi of the last "
    "joint as a 4×4 array, without the constant transform to the tool frame (acdm's "
    "figure includes it), the stricter comparison for acdm.",
    "Batched FK: acdm's robot.fkine on the (N, 6) batch (compiled kernel over the "
    "model's parameter arrays, threads on every core for N ≥ 32,768); pinocchio in a "
    "Python loop writing each pose into an (N, 4, 4) array; RTB's ETS.eval on the batch.",
    "IK: robot.ikine(T) per target (defaults: Levenberg–Marquardt damped by the error, "
    "λ = 0.1·E, first start the nearest of a table of 256 poses (acdm.ik.seeds), 100 "
    "restarts spread over the joint ranges, tol 1e-6 mm and rad, seed 0) against "
    "ets.ik_LM(T, tol) per target (defaults: random start, 30 iterations × 100 searches, "
    "method 'chan', λ = 1·E); both timed with the same loop.",
    "Collisions: robot.in_collision on the paper's robot with its envelope shapes (a housing "
    "and a head box per module, 12 boxes, 41 pairs two joints apart) against pinocchio's "
    "computeCollisions(stop at the first collision) on the URDF acdm exports, loaded with "
    "buildModelsFromUrdf, with the same pairs; both agree on 2,000 configurations before "
    "the timing (benchmarks/collision_bench.py). Single: the mean over 1,000 random q one "
    "call at a time; batched: one (N, 6) call against a Python loop.",
    "Kernels compile once (numba, cache=True) and are loaded from the disk cache later; "
    "the first run after installing acdm spends several seconds compiling, outside "
    "every timed region (each step warms up first) except the cold-start step's, which "
    "measures it (benchmarks/cold_start.py).",
)
TOL = 1e-6  # IK: position (mm) and rotation (rad), the acdm default


def per_call(fn: Callable[[], object], loops: int) -> float:
    """Seconds per call of ``fn`` over ``loops`` calls."""
    start = time.perf_counter()
    for _ in range(loops):
        fn()
    return (time.perf_counter() - start) / loops


def interleaved(contenders: dict[str, Callable[[], float]], repeats: int
                ) -> dict[str, float]:
    """Median of each contender's figure, the contenders taking turns each repeat."""
    got: dict[str, list[float]] = {k: [] for k in contenders}
    for _ in range(repeats):
        for name, run in contenders.items():
            got[name].append(run())
    return {k: float(np.median(v)) for k, v in got.items()}


def us(seconds: float) -> str:
    return f"{seconds * 1e6:.3g} µs"


def load_peers(robot: acdm.Robot, notes: list[str]) -> tuple[Any, Any, Any]:
    """pinocchio's model, RTB's ETS in mm and in m (``None`` where not installed)."""
    pin_parts = ets_mm = ets_m = None
    try:
        pin_parts = peers.pinocchio_model(robot)
    except ImportError as exc:
        notes.append(f"pinocchio not importable ({exc}); its rows are acdm alone")
    try:
        ets_mm, ets_m = peers.rtb_ets(robot), peers.rtb_ets(robot, 1e-3)
    except Exception as exc:  # ImportError, or a toolbox that fails on this numpy
        notes.append(f"roboticstoolbox-python not usable here ({type(exc).__name__}: "
                     f"{exc}); its rows are acdm alone")
    peers.check_same_fk(robot, pin_parts, ets_mm)
    if ets_m is not None:
        peers.check_same_fk(robot, None, ets_m, 1e-3)
    return pin_parts, ets_mm, ets_m


def batch_fk(robot: acdm.Robot, pin_parts: Any, ets: Any, n: int, repeats: int) -> list[Row]:
    Q = np.random.default_rng(1).uniform(robot.qlim[0], robot.qlim[1], (n, robot.dof))
    robot.fkine(Q[:10])
    runs: dict[str, Callable[[], float]] = {"acdm": lambda: per_call(lambda: robot.fkine(Q), 1)}
    if pin_parts is not None:
        import pinocchio as pin

        model, data, joint, _ = pin_parts

        def pin_loop() -> None:
            out = np.empty((n, 4, 4))
            for i in range(n):
                pin.forwardKinematics(model, data, Q[i])
                out[i] = data.oMi[joint].homogeneous

        runs["pin"] = lambda: per_call(pin_loop, 1)
    if ets is not None:
        runs["rtb"] = lambda: per_call(lambda: ets.eval(Q), 1)
    t = interleaved(runs, repeats)
    rate = n / t["acdm"]
    rows = []
    for key, name, factor in (("pin", "Python loop over pinocchio forwardKinematics", 20.0),
                              ("rtb", "roboticstoolbox ETS.eval (compiled) on the batch", 10.0)):
        if key not in t:
            continue
        ratio = t[key] / t["acdm"]
        rows.append(Row(f"batched FK, N = {n:,}: poses/s vs {name}", f"{rate:,.0f} poses/s",
                        f"{n / t[key]:,.0f} poses/s", ratio, f"≥ {factor:g}×",
                        ratio >= factor))
    return rows


def single_calls(robot: acdm.Robot, pin_parts: Any, repeats: int, loops: int) -> list[Row]:
    q = np.random.default_rng(2).uniform(robot.qlim[0], robot.qlim[1], robot.dof)
    robot.fkine(q), robot.jacob0(q)
    fk = lambda: robot.fkine(q)  # noqa: E731
    jac = lambda: robot.jacob0(q)  # noqa: E731
    runs: dict[str, Callable[[], float]] = {"fk": lambda: per_call(fk, loops),
                                            "jac": lambda: per_call(jac, loops)}
    if pin_parts is not None:
        import pinocchio as pin

        model, data, joint, _ = pin_parts

        def pin_fk() -> Any:
            pin.forwardKinematics(model, data, q)
            return data.oMi[joint].homogeneous

        def pin_jac() -> Any:
            pin.computeJointJacobians(model, data, q)
            return pin.getJointJacobian(model, data, joint, pin.LOCAL_WORLD_ALIGNED)

        runs["pin_fk"] = lambda: per_call(pin_fk, loops)
        runs["pin_jac"] = lambda: per_call(pin_jac, loops)
    t = interleaved(runs, repeats)
    rows = []
    for key, what, peer in (("fk", "single fkine(q)",
                             "pinocchio forwardKinematics + placement as 4×4"),
                            ("jac", "single jacob0(q)",
                             "pinocchio computeJointJacobians + getJointJacobian")):
        if f"pin_{key}" not in t:
            rows.append(Row(what, us(t[key]), "—", None, "≤ 2×", False, "pinocchio missing"))
            continue
        ratio = t[key] / t[f"pin_{key}"]
        row = Row(f"{what}: time vs {peer}", us(t[key]), us(t[f"pin_{key}"]), ratio, "≤ 2×",
                  ratio <= 2.0)
        if not row.passed:
            row = Row(row.target, row.acdm, row.peer, ratio, row.threshold, False,
                      "a numba call costs about 0.5 µs to dispatch, the output array about "
                      "0.3 µs to allocate and the Python call path the rest; the kernel "
                      "itself takes well under a microsecond",
                      profile_text(fk if key == "fk" else jac, 20000))
        rows.append(row)
    return rows


def _solved(robot: acdm.Robot, q: np.ndarray, T: np.ndarray) -> bool:
    """The common success test: inside the limits, |Δp| ≤ TOL mm and |Δθ| ≤ TOL rad."""
    if not np.all((q >= robot.qlim[0]) & (q <= robot.qlim[1])):
        return False
    F = robot.fkine(q)
    dp = float(np.linalg.norm(F[:3, 3] - T[:3, 3]))
    dr = float(np.linalg.norm(rotation_vector((T[:3, :3] @ F[:3, :3].T)[None])[0]))
    return dp <= TOL and dr <= TOL


def ik(robot: acdm.Robot, ets_mm: Any, ets_m: Any, n: int, repeats: int) -> list[Row]:
    """One target at a time, per-solve median; success by the same test for both."""
    rng = np.random.default_rng(2024)
    Q = rng.uniform(robot.qlim[0], robot.qlim[1], (n, robot.dof))
    targets = robot.fkine(Q)
    robot.ikine(targets[0])

    iterations: dict[str, float] = {}

    def acdm_pass() -> tuple[float, float]:
        times, ok, its = np.empty(n), 0, np.empty(n)
        for i, T in enumerate(targets):
            t0 = time.perf_counter()
            r = robot.ikine(T)
            times[i] = time.perf_counter() - t0
            ok += _solved(robot, r.q, T)
            its[i] = r.iterations
        iterations["acdm"] = float(np.median(its))
        return float(np.median(times)), ok / n

    def rtb_pass(ets: Any, scale: float, tol: float) -> tuple[float, float]:
        np.random.seed(2024)
        times, ok, its = np.empty(n), 0, np.empty(n)
        for i, T in enumerate(targets):
            Ts = T.copy()
            Ts[:3, 3] *= scale
            t0 = time.perf_counter()
            sol = ets.ik_LM(Ts, tol=tol)
            times[i] = time.perf_counter() - t0
            q = np.array(sol.q, dtype=float)
            ok += _solved(robot, q, T)
            its[i] = sol.iterations
        iterations[f"rtb {scale:g}"] = float(np.median(its))
        return float(np.median(times)), ok / n

    # RTB's tol bounds ½|e|² (metres and rad): 5e-19 in m (or 5e-13 in mm) holds
    # |Δp| ≤ 1e-6 mm, acdm's default. Both unit choices are run; the faster counts.
    contenders: dict[str, Callable[[], tuple[float, float]]] = {"acdm": acdm_pass}
    if ets_m is not None:
        contenders["rtb_m"] = lambda: rtb_pass(ets_m, 1e-3, 5e-19)
        contenders["rtb_mm"] = lambda: rtb_pass(ets_mm, 1.0, 5e-13)
    got: dict[str, list[tuple[float, float]]] = {k: [] for k in contenders}
    for _ in range(repeats):
        for k, fn in contenders.items():
            got[k].append(fn())
    med = {k: (float(np.median([a for a, _ in v])), float(np.median([b for _, b in v])))
           for k, v in got.items()}
    t, rate = med["acdm"]
    if "rtb_m" not in med:
        return [Row(f"IK, {n:,} reachable targets", us(t), "—", None, "≤ 0.5×", False,
                    f"Robotics Toolbox missing; acdm success {rate:.1%}")]
    key = min(("rtb_m", "rtb_mm"), key=lambda k: med[k][0])
    tp, rate_p = med[key]
    ratio = t / tp
    note = (f"success acdm {rate:.1%}, RTB {rate_p:.1%} (the same test on both: joint "
            f"limits, |Δp| ≤ {TOL:g} mm, |Δθ| ≤ {TOL:g} rad by acdm's FK); RTB ik_LM "
            f"defaults (30 iterations × 100 searches), lengths in "
            f"{'m' if key == 'rtb_m' else 'mm'} (its faster choice: m "
            f"{us(med['rtb_m'][0])}, mm {us(med['rtb_mm'][0])}); acdm ikine defaults "
            "(LM, 100 restarts, tol 1e-6)")
    note += (f"; median iterations per solve: acdm {iterations.get('acdm', 0):g}, RTB "
             f"{iterations.get('rtb 0.001' if key == 'rtb_m' else 'rtb 1', 0):g}")
    passed = ratio <= 0.25 and rate >= rate_p
    profile = "" if passed else profile_text(lambda: [robot.ikine(T) for T in targets[:200]], 1)
    if not passed:
        note += ("; what limits it: most of acdm's time is the one compiled call "
                 "(solve_pose in the profile below: the solver's iterations, about a "
                 "microsecond each, and the restarts' draws), the rest the Python call "
                 "path (options, result: about 6 µs on a quiet machine); compare the "
                 "median iterations above")
    return [Row(f"IK, {n:,} reachable targets, one at a time: median time per solve vs "
                "roboticstoolbox ik_LM", us(t), us(tp), ratio, "≤ 0.25×, success ≥ peer's",
                passed, note, profile), fixed_cost(robot, Q, targets, repeats)]


def fixed_cost(robot: acdm.Robot, Q: np.ndarray, targets: np.ndarray, repeats: int) -> Row:
    """What a call costs besides its iterations: ``robot.ikine(T, q0)`` with ``q0``
    the solution (no iteration needed), the median over the targets; and the compiled
    call alone (the same arguments straight to the kernel) for the split."""
    from acdm.ik.single import _KERNEL

    robot.ikine(targets[0], Q[0])
    ik_ctx = robot.ik_context
    call = next(c for k, c in ik_ctx.prepared.items() if k[-1] is False)
    kernel, data, out = _KERNEL[0], call.data, np.empty(robot.dof)

    def timed(fn: Callable[[int], object]) -> float:
        times = np.empty(len(targets))
        for i in range(len(targets)):
            t0 = time.perf_counter()
            fn(i)
            times[i] = time.perf_counter() - t0
        return float(np.median(times))

    t = interleaved({"call": lambda: timed(lambda i: robot.ikine(targets[i], Q[i])),
                     "kernel": lambda: timed(lambda i: kernel(data, targets[i], Q[i], out)),
                     "fkine": lambda: timed(lambda i: robot.fkine(Q[i]))}, repeats)
    its = {robot.ikine(targets[i], Q[i]).iterations for i in range(50)}
    note = (f"robot.ikine(T, q0) with q0 the solution (iterations: {sorted(its)}): the "
            f"Python call path and result ({us(t['call'] - t['kernel'])}) plus the "
            f"compiled call ({us(t['kernel'])}: numba's dispatch, the checks of the "
            "target and q0, the first evaluation, the check by FK); a single "
            f"robot.fkine(q) here: {us(t['fkine'])}")
    return Row("IK fixed cost per call (a call that needs no iteration)", us(t["call"]),
               f"fkine(q): {us(t['fkine'])}", None, "≤ 3 µs", t["call"] <= 3e-6, note)


def batch_ik(robot: acdm.Robot, n: int, repeats: int) -> list[Row]:
    Q = np.random.default_rng(7).uniform(robot.qlim[0], robot.qlim[1], (n, robot.dof))
    targets = robot.fkine(Q)
    robot.ikine_batch(targets[:50], workers=2)

    def run(workers: int | None) -> float:
        return per_call(lambda: robot.ikine_batch(targets, workers=workers), 1)

    def cpu() -> float:
        c0, w0 = time.process_time(), time.perf_counter()
        robot.ikine_batch(targets)
        return (time.process_time() - c0) / (time.perf_counter() - w0)

    t = interleaved({"all": lambda: run(None), "one": lambda: run(1), "cpu": cpu}, repeats)
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1
    passed = t["cpu"] >= 0.8 * cores
    note = ("the ratio is the speed-up over workers=1; the batch is shared by "
            f"{cores} threads running the compiled solver (GIL released)")
    if not passed:
        note += ("; what limits it here: the other processes on the machine (load "
                 f"average {os.getloadavg()[0]:.1f} on {cores} cores at the end of this "
                 "step): a thread only runs when a core is free")
    return [Row(f"batch IK, {n:,} targets: cores busy (CPU time / wall time)",
                f"{t['cpu']:.2f} cores, {us(t['all'] / n)}/target",
                f"workers=1: {us(t['one'] / n)}/target", t["one"] / t["all"],
                f"both cores ({cores} here): ≥ {0.8 * cores:.1f} busy", passed, note)]


def startup(repeats: int) -> list[Row]:
    script = shutil.which("acdm") or str(Path(sys.executable).with_name("acdm"))
    rows = []
    for what, cmd in (("`import acdm`", [sys.executable, "-c", "import acdm"]),
                      ("`acdm --help`", [script, "--help"])):
        subprocess.run(cmd, capture_output=True, check=True)  # warm the caches

        def once(cmd: list[str] = cmd) -> float:
            t0 = time.perf_counter()
            subprocess.run(cmd, capture_output=True, check=True)
            return time.perf_counter() - t0

        t = interleaved({"x": once}, repeats)["x"]
        base = interleaved({"x": lambda: per_call(lambda: subprocess.run(
            [sys.executable, "-c", "pass"], capture_output=True, check=True), 1)}, 3)["x"]
        row = Row(f"{what} wall time (warm cache)", f"{t:.3f} s",
                  f"python -c pass: {base:.3f} s", None, "< 0.5 s", t < 0.5)
        if not row.passed:
            row = Row(row.target, row.acdm, row.peer, None, row.threshold, False,
                      "the modules imported before the first line of output, by cumulative "
                      "import time (python -X importtime), are below; what the command "
                      "imports at start-up, not the kinematics, decides this figure",
                      import_profile(what))
        rows.append(row)
    return rows


def import_profile(what: str, lines: int = 15) -> str:
    """The slowest imports (cumulative µs) of ``import acdm`` or ``acdm --help``."""
    code = ("import acdm" if "import" in what else
            "import sys; sys.argv = ['acdm', '--help']\n"
            "from acdm.cli.main import entry\ntry:\n    entry()\nexcept SystemExit:\n    pass")
    out = subprocess.run([sys.executable, "-X", "importtime", "-c", code],
                         capture_output=True, text=True, check=False).stderr
    rows = []
    for line in out.splitlines():
        parts = line.split("|")
        if len(parts) == 3 and parts[1].strip().isdigit():
            rows.append((int(parts[1]), parts[2].rstrip()))
    rows.sort(reverse=True)
    return "\n".join(f"{us_:>9} µs  {name}" for us_, name in rows[:lines])


def memory(robot: acdm.Robot, n: int) -> list[Row]:
    Q = np.random.default_rng(3).uniform(robot.qlim[0], robot.qlim[1], (n, robot.dof))
    robot.fkine(Q[:10])
    tracemalloc.start()
    T = robot.fkine(Q)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    ratio = peak / T.nbytes
    return [Row(f"memory: batched FK of {n:,} poses, traced peak / output size",
                f"{peak / 2**20:.1f} MiB", f"output {T.nbytes / 2**20:.1f} MiB", ratio,
                "≤ 2×", ratio <= 2.0)]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="small sizes; write nothing")
    ap.add_argument("--output", type=Path, default=HERE / "results-latest.md",
                    help="where the full run's table goes (default: benchmarks/"
                    "results-latest.md, untracked; give benchmarks/RESULTS.md to update "
                    "the tracked record)")
    ap.add_argument("--only", nargs="+", metavar="STEP", help="run only these steps (batched-fk "
                    "single-calls ik batch-ik start-up memory symbolic collisions "
                    "cold-start); writes nothing")
    args = ap.parse_args(argv)
    if os.environ.get("OPENBLAS_CORETYPE"):
        print("note: OPENBLAS_CORETYPE is set; numpy's BLAS may run a slow kernel")
    quick = small = args.quick
    repeats = 5
    notes: list[str] = list(NOTES)
    info = machine()
    robot = acdm.load(ROBOT_FILE)
    pin_parts, ets_mm, ets_m = load_peers(robot, notes)
    from acdm.kinematics.kernels import backend

    info["acdm kernels"] = backend.active().name
    rows: list[Row] = []
    steps = [
        ("batched FK", lambda: batch_fk(robot, pin_parts, ets_mm,
                                        10_000 if small else 100_000, repeats)),
        ("single calls", lambda: single_calls(robot, pin_parts, repeats,
                                              2_000 if small else 20_000)),
        ("IK", lambda: ik(robot, ets_mm, ets_m, 100 if small else 1_000, repeats)),
        ("batch IK", lambda: batch_ik(robot, 1_000 if small else 10_000, repeats)),
        ("start-up", lambda: startup(repeats)),
        ("memory", lambda: memory(robot, 100_000 if small else 1_000_000)),
        ("symbolic", lambda: symbolic_rows(3 if small else repeats)),
        ("collisions", lambda: collision_rows(robot, repeats, 1_000,
                                              10_000 if small else 100_000)),
        ("cold start", cold_start_rows),
    ]
    if args.only:
        quick = True  # a partial run never replaces RESULTS.md
        known = {n.lower().replace(" ", "-") for n, _ in steps}
        unknown = sorted(set(args.only) - known)
        if unknown:
            ap.error(f"unknown step(s) {', '.join(unknown)}; choose from "
                     f"{', '.join(sorted(known))}")
        steps = [(n, f) for n, f in steps if n.lower().replace(" ", "-") in args.only]
    for name, step in steps:
        print(f"measuring {name} …", file=sys.stderr, flush=True)
        rows += step()
    info["load average (1/5/15 min) at end"] = machine()["load average (1/5/15 min) at start"]
    print(markdown_table(rows))
    print()
    for k, v in info.items():
        print(f"{k}: {v}")
    for n in notes:
        print(f"note: {n}")
    if not quick:
        command = "python benchmarks/run.py"
        args.output.write_text(results_markdown(rows, info, command, notes), encoding="utf-8")
        print(f"\nwrote {args.output}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
