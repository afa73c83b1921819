"""IK for robots of fewer than 6 joints: position-only and free-yaw options, advice in
the page's words, numbers typed with a decimal comma."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from starlette.testclient import TestClient

import acdm
from acdm.robots.serial import Robot
from acdm.web.wording import ik_reason
from tests.web.conftest import EXAMPLES

SOLVER_WORDS = ("restarts=", "more restarts", "q0", "looser tol", "mask")


def example(client: TestClient, name: str) -> dict[str, Any]:
    data: dict[str, Any] = client.get(f"/api/examples/{name}").json()["robot"]
    return data


def start(name: str) -> tuple[Robot, np.ndarray]:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, Robot)
    lo, hi = robot.qlim
    return robot, lo + 0.45 * (hi - lo)


@pytest.mark.parametrize("name", ["cylindrical-5dof", "primitives-5dof"])
def test_a_40_mm_move_of_a_5_dof_arm(client: TestClient, name: str) -> None:
    robot, q = start(name)
    T = robot.fkine(q)
    pose = client.post("/api/fk", json={"robot": example(client, name), "q": q.tolist()})
    tool = next(iter(pose.json()["tool"].values()))
    moved = np.array(tool["xyz"]) + np.array([-40.0, 0.0, 0.0])
    target = {"xyz": moved.tolist(), "rpy": tool["rpy"]}
    body = {"robot": example(client, name), "target": target, "q0": q.tolist()}
    full = client.post("/api/ik", json=body).json()
    assert not full["success"]
    assert "Position only" in full["reason"] and "Free yaw" in full["reason"]
    assert not any(w in full["reason"] for w in SOLVER_WORDS), full["reason"]
    assert not any(w in full["summary"].split("(", 1)[1] for w in SOLVER_WORDS)
    for orientation in ("ignore", "free-yaw"):
        got = client.post("/api/ik", json={**body, "orientation": orientation}).json()
        assert got["success"], got["reason"]
        reached = np.array(got["reached"]["xyz"])
        assert np.linalg.norm(reached - target["xyz"]) < 1e-4
        assert np.linalg.norm(reached - T[:3, 3]) == pytest.approx(40.0, abs=1e-4)


def test_free_yaw_keeps_the_tilt(client: TestClient) -> None:
    robot, q = start("cylindrical-5dof")
    T = robot.fkine(q)
    tool = next(iter(client.post("/api/fk", json={"robot": example(client, "cylindrical-5dof"),
                                                   "q": q.tolist()}).json()["tool"].values()))
    moved = np.array(tool["xyz"]) + np.array([0.0, -40.0, 0.0])
    target = {"xyz": moved.tolist(), "rpy": tool["rpy"]}
    got = client.post("/api/ik", json={"robot": example(client, "cylindrical-5dof"),
                                        "target": target, "q0": q.tolist(),
                                        "orientation": "free-yaw"}).json()
    assert got["success"]
    R = np.array(got["reached"]["matrix"])[:3, :3]
    # reached = RotZ(φ) · target: the tilt kept (the rotation's last row), the yaw free
    assert np.allclose(R[2], T[2, :3], atol=1e-5)


def test_numbers_typed_with_a_decimal_comma(client: TestClient) -> None:
    robot, q = start("scara-4dof")
    T = robot.fkine(q)
    tool = next(iter(client.post("/api/fk", json={"robot": example(client, "scara-4dof"),
                                                   "q": q.tolist()}).json()["tool"].values()))
    typed = [f"{v:.6f}".replace(".", ",") for v in tool["xyz"]]
    got = client.post("/api/ik", json={"robot": example(client, "scara-4dof"),
                                        "target": {"xyz": typed, "rpy": tool["rpy"]},
                                        "q0": q.tolist()})
    assert got.status_code == 200 and got.json()["success"]
    assert np.allclose(np.array(got.json()["target"])[:3, 3], T[:3, 3], atol=1e-6)
    for bad in ("1,234.5", "abc", "", "1,2,3"):
        r = client.post("/api/ik", json={"robot": example(client, "scara-4dof"),
                                          "target": {"xyz": [bad, "0", "0"]}})
        assert r.status_code == 422 and "target.xyz.0" in r.json()["error"]["message"], bad


def test_six_joint_advice_names_no_choice() -> None:
    reason = ("no solution found in 101 attempts (best error: err_pos = 2 mm, err_rot = 0 "
              "rad; tolerance 1e-06 mm, 1e-06 rad); no bound excludes the target, so it may "
              "be reachable: try more restarts (restarts=100 now), a start q0 near a "
              "solution, or a looser tol")
    text = ik_reason(reason, False, 6, "full")
    assert text.startswith("no solution found in 101 attempts")
    assert "move the joints nearer" in text and "Position only" not in text
    assert not any(w in text.split(")", 1)[1] for w in SOLVER_WORDS)
    out = "target position is out of reach: 900 mm from the first joint axis"
    assert ik_reason(out, False, 6, "full") == out  # a proof of no reach stays as it is


def test_payload_typed_with_a_decimal_comma(client: TestClient) -> None:
    robot = example(client, "arm-6dof")
    typed = client.post("/api/torque", json={"robot": robot, "payload_kg": "1,5",
                                              "com": ["0", "0", "12,5"]}).json()
    plain = client.post("/api/torque", json={"robot": robot, "payload_kg": 1.5,
                                              "com": [0, 0, 12.5]}).json()
    assert typed["payload"] == plain["payload"] == {"mass_kg": 1.5, "com": [0.0, 0.0, 12.5]}
    assert [j["torque"] for j in typed["joints"]] == [j["torque"] for j in plain["joints"]]
    bad = client.post("/api/torque", json={"robot": robot, "payload_kg": "-1"})
    assert bad.status_code == 422
