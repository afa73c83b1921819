"""Simulation checks and the CSV output (read back)."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from acdm.dynamics import Payload
from acdm.errors import ModelError
from acdm.motion.cartesian import quaternion_to_matrix
from acdm.motion.csv_out import csv_header, write_csv
from tests.dynamics.helpers import example, horizontal_arm

ROBOT = example("paper-6dof")
Q0 = np.array([0, 0.3, 0.4, 0, 0.5, 0.0])
Q1 = np.array([0.8, 0.9, 0.2, 0.3, 0.2, 0.4])


def test_ok_motion() -> None:
    tr = ROBOT.jtraj(Q0, Q1, duration=3 * ROBOT.fastest_time(Q0, Q1))
    res = ROBOT.simulate(tr, payload=Payload(2.0))
    assert res.ok and not res.failing.any() and res.first_failure() is None
    assert np.allclose(res.tau, ROBOT.rne(tr.q, tr.qd, tr.qdd, payload=Payload(2.0)))
    assert np.allclose(res.tool, ROBOT.fkine(tr.q))
    s = res.summary()
    assert s["verdict"] == "ok" and s["samples"] == len(tr)
    assert s["joints"][0]["peak_speed_ratio"] == pytest.approx(
        (np.abs(tr.qd[:, 0]) / ROBOT.limits[0].max_speed).max())


def test_fastest_motion_fails_on_inertial_torque() -> None:
    """At full speed the quintic's accelerations overload R3 (a real finding, not a
    speed failure: the speeds are within their limits)."""
    res = ROBOT.simulate(ROBOT.jtraj(Q0, Q1), payload=Payload(2.0))
    assert not res.over_speed.any() and res.over_torque[:, 2].any() and not res.ok
    slow = ROBOT.jtraj(Q0, Q1, duration=3 * ROBOT.fastest_time(Q0, Q1))
    static = ROBOT.gravload(slow.q, payload=Payload(2.0))
    assert (np.abs(static) / 220)[:, 2].max() < 1  # it is the dynamics, not the weight


def test_speed_failure_named() -> None:
    tr = ROBOT.jtraj(Q0, Q1, duration=0.2)
    res = ROBOT.simulate(tr, gravity=(0, 0, 0), torque_limit="peak")
    first = res.first_failure()
    assert not res.ok and first is not None and res.over_speed.any()
    k = first["sample"]
    assert res.failing[k] and not res.failing[:k].any()
    speeding = int(np.argmax(res.over_speed.any(axis=1)))
    assert speeding >= k
    if speeding == k:
        assert any("speed" in r for r in first["reasons"])


def test_torque_failure_rated_vs_peak() -> None:
    """80 kg at the horizontal arm's tool is over rated (R1, R2) but within peak."""
    robot = horizontal_arm()
    tr = robot.jtraj([0.0, 0.0], [0.05, 0.0], duration=5.0, rate=10)  # quasi-static
    rated = robot.simulate(tr, payload=Payload(80.0))
    assert not rated.ok and rated.over_torque[:, 1].all()
    assert "R2 torque" in " ".join(rated.first_failure()["reasons"])  # type: ignore[index]
    peak = robot.simulate(tr, payload=Payload(80.0), torque_limit="peak")
    assert peak.ok
    with pytest.raises(ModelError, match="torque_limit"):
        robot.simulate(tr, torque_limit="max")


def test_range_failure() -> None:
    scara = example("scara-4dof")
    tr = scara.jtraj([0, 0, 0, 0], [0, 0, 200.0, 0])  # the stroke is 0..150 mm
    res = scara.simulate(tr)
    assert not res.ok and res.out_of_range[:, 2].any() and not res.out_of_range[:, [0, 1, 3]].any()
    assert "D3 out of range" in res.first_failure()["reasons"]  # type: ignore[index]


def test_csv_roundtrip(tmp_path: Path) -> None:
    tr = ROBOT.jtraj(Q0, Q1, rate=50)
    res = ROBOT.simulate(tr, payload=Payload(1.0, (0, 0, 20)))
    file = write_csv(res, tmp_path / "sub" / "trajectory.csv")
    with file.open(encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    head, body = rows[0], np.array(rows[1:], dtype=float)
    assert head == csv_header(res) and len(head) == 1 + 4 * 6 + 7
    assert head[0] == "t [s]" and "tau_R3 [N·m]" in head and head[-4:] == ["qw", "qx", "qy", "qz"]
    assert body.shape == (len(tr), len(head))
    col = {h: body[:, i] for i, h in enumerate(head)}
    np.testing.assert_array_equal(col["t [s]"], tr.t)             # exact round trip
    np.testing.assert_array_equal(col["q_R2 [rad]"], tr.q[:, 1])
    np.testing.assert_array_equal(col["qdd_R6 [rad/s²]"], tr.qdd[:, 5])
    np.testing.assert_array_equal(col["tau_R2 [N·m]"], res.tau[:, 1])
    np.testing.assert_array_equal(col["z [mm]"], res.tool[:, 2, 3])
    quat = body[:, -4:]
    assert np.allclose(np.linalg.norm(quat, axis=1), 1.0)
    assert np.allclose(quaternion_to_matrix(quat), res.tool[:, :3, :3], atol=1e-12)


def test_csv_units_of_a_displacement_joint(tmp_path: Path) -> None:
    scara = example("scara-4dof")
    res = scara.simulate(scara.jtraj([0, 0, 10, 0], [0.2, 0.1, 50, 0.3], rate=20))
    head = csv_header(res)
    assert "q_D3 [mm]" in head and "qd_D3 [mm/s]" in head and "tau_D3 [N]" in head
    assert math.isclose(float(write_csv(res, tmp_path / "t.csv").stat().st_size > 0), 1.0)


def test_tree_records_the_first_end_effector_by_default() -> None:
    tree = example("torso-two-arms")
    tr = tree.jtraj(np.zeros(7), np.full(7, 0.3), rate=20)
    res = tree.simulate(tr, payload=Payload(1.0, end_effector="R7"))
    assert np.allclose(res.tool, tree.fkine(tr.q, "R4"))
    other = tree.simulate(tr, end_effector="R7")
    assert np.allclose(other.tool, tree.fkine(tr.q, "R7"))
