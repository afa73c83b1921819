"""The text ``acdm simulate`` prints and the title of its joint plot, for serial robots,
trees and closed chains alike."""

from __future__ import annotations

from pathlib import Path

from acdm.motion.simulate import SimulationResult
from acdm.report.formatting import numeric, table
from acdm.robots.closed import ParallelRobot
from acdm.robots.serial import Robot

__all__ = ["plot_title", "summary_text"]


def summary_text(robot: Robot | ParallelRobot, res: SimulationResult, files: list[Path],
                  payload_kg: float, cartesian: bool, rate: float) -> str:
    s = res.summary()
    kind = "Cartesian (straight tool line)" if cartesian else "joint-space"
    profile = res.trajectory.profile.removeprefix("cartesian/")
    lines = [f"{robot.name}: {kind} motion, {profile} profile, "
             f"{numeric(s['duration_s'], 4)} s, {s['samples']} samples at {rate:g} Hz, "
             f"payload {numeric(payload_kg, 4)} kg", ""]
    rows = []
    for j, kind_j in zip(s["joints"], res.kinds, strict=True):
        unit = "N·m" if kind_j == "R" else "N"
        def pct(v: float | None) -> str:
            return "?" if v is None else f"{100 * v:.1f}%"
        effort = j["peak_torque_Nm" if kind_j == "R" else "peak_force_N"]
        rows.append([j["name"], "?" if effort is None else f"{numeric(effort, 4)} {unit}",
                     pct(j["peak_torque_ratio"]), pct(j["peak_peak_ratio"]),
                     pct(j["peak_speed_ratio"])])
    lines.append(table(["joint", "peak |τ|", "of rated", "of peak", "peak speed of limit"],
                       rows))
    lines.append("")
    if s["unknown"]:
        lines.append(f"not checked (limits unknown): {', '.join(s['unknown'])}")
    if res.ik_failed_at is not None:
        lines.append(f"{res.solver} FAILED at sample {res.ik_failed_at} "
                     f"(t = {res.ik_time or 0.0:.4g} s): "
                     f"{res.ik_reason}; the {s['samples']} samples before it were simulated")
    if res.ok:
        lines.append(f"verdict: OK, every sample within the ranges, speed limits and "
                     f"{res.torque_limit} torques")
    else:
        first = s["first_failure"]
        t = "?" if first["t_s"] is None else f"{first['t_s']:.4g} s"
        lines.append(f"verdict: FAIL at sample {first['sample']} (t = {t}): "
                     f"{'; '.join(first['reasons'])} ({s['failing_samples']} of "
                     f"{s['samples']} samples fail)")
    lines.append("wrote " + ", ".join(str(f) for f in files))
    return "\n".join(lines)


def plot_title(res: SimulationResult) -> str:
    verdict = "OK" if res.ok else "FAIL"
    return (f"{res.trajectory.profile} motion, {res.trajectory.duration:.3g} s — {verdict} "
            f"(torque vs {res.torque_limit})")
