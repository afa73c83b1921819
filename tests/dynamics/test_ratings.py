"""Rating checks: statuses, margins, flags."""

from __future__ import annotations

import numpy as np
import pytest

import acdm
from acdm.dynamics import Payload, check_ratings
from acdm.dynamics.ratings import effort_ratio
from acdm.errors import ModelError
from acdm.kinematics.limits import JointLimit
from tests.dynamics.helpers import example, horizontal_arm

LIMITS = [JointLimit("R1", "R", -3.0, 3.0, 1.0, 100.0, 400.0, True),
          JointLimit("D2", "D", 0.0, 150.0, 500.0, 400.0, 1000.0, True),
          JointLimit("R3", "R", -3.0, 3.0, None, None, None, False)]


def test_statuses_and_margins() -> None:
    report = check_ratings([-100.0, 1000.0, 5.0], LIMITS)
    r1, d2, r3 = report.joints
    assert (r1.status, d2.status, r3.status) == ("ok", "over rated", "unknown")
    assert r1.margin == 0.0 and r1.margin_fraction == 0.0
    assert d2.margin == -600.0 and d2.margin_fraction == pytest.approx(-1.5)
    assert d2.unit == "N" and r1.unit == "N·m"
    assert r3.margin is None and r3.margin_fraction is None
    assert not report.ok and report.within_peak
    assert report.failing == ("D2",) and report.unknown == ("R3",)
    over = check_ratings([-400.5, 0.0, 0.0], LIMITS)
    assert over.joints[0].status == "over peak" and not over.within_peak
    fine = check_ratings([99.0, -399.0, 1e9], LIMITS)
    assert fine.ok and fine.failing == ()


def test_to_dict_is_json_ready() -> None:
    import json

    data = check_ratings([150.0, 0.0, 1.0], LIMITS).to_dict()
    text = json.dumps(data, allow_nan=False)
    assert json.loads(text)["failing"] == ["R1"]
    assert data["joints"][2]["status"] == "unknown"


def test_effort_ratio() -> None:
    ratio = effort_ratio([[50.0, -200.0, 3.0]], LIMITS)
    assert ratio[0, 0] == 0.5 and ratio[0, 1] == 0.5 and np.isnan(ratio[0, 2])
    assert effort_ratio([400.0, 0.0, 0.0], LIMITS, "peak")[0] == 1.0


def test_wrong_number_of_torques() -> None:
    with pytest.raises(ModelError, match="3 joint torques"):
        check_ratings([1.0], LIMITS)


def test_robot_report_flags_the_overloaded_joint() -> None:
    """Arm held horizontal: R2 (Type 2, rated 220 N·m) at 0.3 m fails above
    220 / (g·0.3) ≈ 74.8 kg, R1 (rated 580 N·m) above (580/g − 8.5·0.4)/0.7 ≈ 79.6 kg."""
    robot = horizontal_arm()
    ok = robot.torque_report([0.0, 0.0], payload=Payload(70.0))
    assert ok.ok, ok.to_dict()
    bad = robot.torque_report([0.0, 0.0], payload=Payload(80.0))
    assert bad.failing == ("R1", "R2")
    assert robot.torque_report([0.0, 0.0], payload=Payload(77.0)).failing == ("R2",)
    assert bad.joints[1].status == "over rated"
    # pointing straight up, no joint carries a torque
    up = robot.torque_report([np.pi / 2, 0.0], payload=Payload(80.0))
    assert up.ok and max(abs(j.torque) for j in up.joints) < 1e-9


def test_unknown_ratings_reported() -> None:
    robot = acdm.load({"name": "mixed", "expression": "R1 · R2",
                       "modules": {"R1": {"type": "Type1"},
                                   "R2": {"kind": "R", "dh": {"alpha": "pi/2", "a": 0, "d": 300,
                                                              "theta": 0}}}})
    report = robot.torque_report([0.0, 0.5], payload=Payload(2.0))
    assert report.unknown == ("R2",)
    assert report.joints[0].status == "ok"


def test_paper_robot_upright_is_unloaded() -> None:
    report = example("paper-6dof").torque_report(np.zeros(6), payload=Payload(5.0))
    assert report.ok
    assert max(abs(j.torque) for j in report.joints) < 1e-9
