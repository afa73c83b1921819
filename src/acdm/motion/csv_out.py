"""Write a simulated motion as CSV: one row per sample.

Columns: ``t [s]``; per joint ``q_<name>``, ``qd_<name>``, ``qdd_<name>``,
``tau_<name>`` with their units in brackets (rad, rad/s, rad/s², N·m for R joints; the
robot length unit, unit/s, unit/s², N for D joints); then the tool pose ``x y z``
(robot length unit, base frame) and its orientation as a unit quaternion
``qw qx qy qz``. Numbers are written in the shortest form that reads back exactly.
"""

from __future__ import annotations

import csv
from pathlib import Path

from acdm.motion.cartesian import matrix_to_quaternion
from acdm.motion.simulate import SimulationResult

__all__ = ["csv_header", "write_csv"]


def csv_header(result: SimulationResult) -> list[str]:
    """The column names (with units) of :func:`write_csv`."""
    u = result.length_unit
    head = ["t [s]"]
    for prefix, units in (("q", ("rad", u)), ("qd", ("rad/s", f"{u}/s")),
                          ("qdd", ("rad/s²", f"{u}/s²")), ("tau", ("N·m", "N"))):
        head += [f"{prefix}_{n} [{units[0] if k == 'R' else units[1]}]"
                 for n, k in zip(result.names, result.kinds, strict=True)]
    return [*head, f"x [{u}]", f"y [{u}]", f"z [{u}]", "qw", "qx", "qy", "qz"]


def write_csv(result: SimulationResult, path: str | Path) -> Path:
    """Write ``result`` to ``path`` (parent directories are created); return the path."""
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tr = result.trajectory
    quat = matrix_to_quaternion(result.tool) if len(tr) else result.tool[:, 0, :]
    with target.open("w", newline="", encoding="utf-8") as fh:
        writer = csv.writer(fh)
        writer.writerow(csv_header(result))
        for k in range(len(tr)):
            row = [tr.t[k], *tr.q[k], *tr.qd[k], *tr.qdd[k], *result.tau[k],
                   *result.tool[k, :3, 3], *quat[k]]
            writer.writerow([repr(float(v)) for v in row])
    return target
