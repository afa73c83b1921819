"""``POST /api/ik/solutions``: every IK branch of a target, named, nearest first.

The names are checked against the robot's own Jacobian (an FK path independent of the
endpoint's product of exponentials): the wrist part is the sign of ``det[z4, z5, z6]``,
an "elbow up" elbow lies higher than the "elbow down" one of the same shoulder and wrist.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st
from starlette.testclient import TestClient

import acdm
from acdm.io.export_tree import matrix_to_rpy
from acdm.web.ik_solutions import solutions_data
from tests.web.conftest import EXAMPLES

ARMS = ["paper-6dof", "spherical-wrist-6dof", "improv-6dof"]
Q = np.array([0.3, -0.5, 0.8, 1.1, -0.7, 2.0])


def mapping(name: str) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text("utf-8"))
    return data


def target_of(robot: Any, q: np.ndarray) -> dict[str, list[float]]:
    T = robot.fkine(q)
    return {"xyz": T[:3, 3].tolist(), "rpy": list(matrix_to_rpy(T[:3, :3]))}


def wrapped(q: np.ndarray) -> np.ndarray:
    return np.angle(np.exp(1j * np.asarray(q)))


def axis_lines(robot: Any, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World joint axes and a point on each, read off the geometric Jacobian:
    ``v_i = z_i × (p_tool − p_i)`` gives ``p_tool + z_i × v_i`` on axis ``i``."""
    J = robot.jacob0(q)
    tool = robot.fkine(q)[:3, 3]
    z = J[3:].T
    points = np.array([tool + np.cross(z[i], J[:3, i]) for i in range(len(z))])
    return z, points


@pytest.fixture(scope="module")
def answers(client: TestClient) -> dict[str, tuple[Any, dict[str, Any]]]:
    out = {}
    for name in ARMS:
        robot = acdm.load(EXAMPLES / f"{name}.yaml")
        body = {"robot": mapping(name), "target": target_of(robot, Q), "q0": [0.0] * 6}
        r = client.post("/api/ik/solutions", json=body)
        assert r.status_code == 200, r.text
        out[name] = (robot, r.json())
    return out


@pytest.mark.parametrize("name", ARMS)
def test_every_listed_solution_meets_the_target(answers: Any, name: str) -> None:
    robot, data = answers[name]
    T = robot.fkine(Q)
    reach = robot.ik_context.branch().length_scale
    sols = data["solutions"]
    assert len(sols) == data["branches"] == 8  # 6R arms of 2 ∥ 3: 2 × 2 × 2 branches
    assert data["rows"] >= 8
    for s in sols:
        F = robot.fkine(np.array(s["q"]))
        assert s["exact"]
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-8 * reach, (name, s)
        assert np.abs(F[:3, :3] - T[:3, :3]).max() <= 1e-8, (name, s)
    # sorted by distance to q0, each branch once (angles differ mod 2π)
    d = [s["distance"] for s in sols]
    assert d == sorted(d)
    assert np.allclose(d, [np.linalg.norm(s["q"]) for s in sols])
    w = np.array([wrapped(s["q"]) for s in sols])
    gaps = [np.abs(wrapped(w[i] - w[j])).max() for i in range(8) for j in range(i)]
    assert min(gaps) > 1e-4
    # the joint values the target came from are one of them
    assert min(np.abs(wrapped(w - Q)).max(axis=1)) < 1e-7


@pytest.mark.parametrize("name", ARMS)
def test_names_are_distinct_and_follow_the_geometry(answers: Any, name: str) -> None:
    robot, data = answers[name]
    sols = data["solutions"]
    names = [s["name"] for s in sols]
    assert len(set(names)) == 8, names
    parts = [dict(zip(("shoulder", "elbow", "wrist"), n.split(", "), strict=True))
             for n in names]
    for s, p in zip(sols, parts, strict=True):
        z, _ = axis_lines(robot, np.array(s["q"]))
        det = np.linalg.det(np.stack([z[3], z[4], z[5]]))
        assert p["wrist"] == ("wrist flip" if det > 0 else "wrist no flip")
    # four of each shoulder branch
    fronts = [s for s, p in zip(sols, parts, strict=True) if p["shoulder"] == "shoulder front"]
    assert len(fronts) == 4
    # an elbow up lies higher than the elbow down of the same shoulder and wrist
    pairs = 0
    for i, p in enumerate(parts):
        if p["elbow"] != "elbow up":
            continue
        j = next(k for k, o in enumerate(parts) if o["elbow"] == "elbow down"
                 and o["shoulder"] == p["shoulder"] and o["wrist"] == p["wrist"])
        zi, pi = axis_lines(robot, np.array(sols[i]["q"]))
        zj, pj = axis_lines(robot, np.array(sols[j]["q"]))
        assert abs(zi[1][2]) < 1e-9 and abs(zj[1][2]) < 1e-9  # axis 2 horizontal here
        assert pi[2][2] > pj[2][2], (names[i], names[j])
        pairs += 1
    assert pairs == 4


def test_the_home_side_is_the_front(client: TestClient) -> None:
    """The solutions of a target reached at the home side's q1 are named front."""
    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    q = np.array([0.0, -0.6, 1.0, 0.2, 0.5, 0.1])
    body = {"robot": mapping("improv-6dof"), "target": target_of(robot, q), "q0": q.tolist()}
    data = client.post("/api/ik/solutions", json=body).json()
    first = data["solutions"][0]
    assert np.allclose(first["q"], q, atol=1e-7) and first["distance"] < 1e-6
    assert first["name"].startswith("shoulder front")


def test_position_only_and_refusals(client: TestClient) -> None:
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    body = {"robot": mapping("paper-6dof"), "target": target_of(robot, Q), "q0": [0.0] * 6}
    r = client.post("/api/ik/solutions", json={**body, "orientation": "free-yaw"})
    assert r.status_code == 422 and "Free yaw" in r.json()["error"]["message"]
    r = client.post("/api/ik/solutions", json={**body, "orientation": "ignore"})
    data = r.json()  # 6 joints, 3 dimensions: a continuum, said in the page's words
    assert r.status_code == 200 and data["continuum"] and data["solutions"] == []
    assert "continuum" in data["note"] and "fixed" not in data["note"]
    r = client.post("/api/ik/solutions", json={**body, "q0": [0.0] * 5})
    assert r.status_code == 422 and "6 joints" in r.json()["error"]["message"]
    closed = yaml.safe_load((EXAMPLES / "five-bar.yaml").read_text("utf-8"))
    r = client.post("/api/ik/solutions", json={"robot": closed, "target": {"xyz": [0, 0, 0]}})
    assert r.status_code == 422 and "closed chain" in r.json()["error"]["message"]


def test_an_unreachable_target_lists_approximations(client: TestClient) -> None:
    body = {"robot": mapping("improv-6dof"), "target": {"xyz": [1e5, 0, 0]}, "q0": [0.0] * 6}
    data = client.post("/api/ik/solutions", json=body).json()
    assert data["solutions"] and not any(s["exact"] for s in data["solutions"])
    assert all(s["err_pos"] > 1e4 for s in data["solutions"])


@lru_cache(maxsize=1)
def improv() -> Any:
    return acdm.load(EXAMPLES / "improv-6dof.yaml")


angle = st.floats(-2.5, 2.5, allow_nan=False)
bent = st.floats(0.3, 2.5).flatmap(lambda a: st.sampled_from([a, -a]))


@settings(max_examples=8, deadline=None)
@given(q1=angle, q2=bent, q3=bent, q4=angle, q5=bent, q6=angle)
def test_every_branch_of_a_random_target_has_its_own_name(
        q1: float, q2: float, q3: float, q4: float, q5: float, q6: float) -> None:
    """IMPROV arm (closed form), away from the singularities: every listed branch meets
    the target and the names tell the branches apart; the generating pose is listed."""
    robot = improv()
    q = np.array([q1, q2, q3, q4, q5, q6])
    T = robot.fkine(q, check_limits="ignore")
    data = solutions_data(robot, T[:3, 3].tolist(), list(matrix_to_rpy(T[:3, :3])),
                          [0.0] * 6, None)
    sols = data["solutions"]
    reach = robot.ik_context.branch().length_scale
    for s in sols:
        F = robot.fkine(np.array(s["q"]))
        assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-8 * reach
    names = [s["name"] for s in sols]
    assert len(set(names)) == len(names)
    assert not any(n.startswith("solution") or "(" in n for n in names)
    in_range = np.all((q >= robot.ik_context.qlim[0]) & (q <= robot.ik_context.qlim[1]))
    if in_range:
        w = np.array([wrapped(s["q"]) for s in sols])
        assert min(np.abs(wrapped(w - q)).max(axis=1)) < 1e-7


def test_a_tree_lists_the_solutions_of_each_end_effector(client: TestClient) -> None:
    robot = acdm.load(EXAMPLES / "torso-two-arms.yaml")
    q = np.clip(np.full(robot.dof, 0.4), robot.ik_context.qlim[0], robot.ik_context.qlim[1])
    for ee in robot.end_effectors:
        T = robot.fkine(q, ee)
        body = {"robot": mapping("torso-two-arms"), "end_effector": ee, "q0": q.tolist(),
                "target": {"xyz": T[:3, 3].tolist(), "rpy": list(matrix_to_rpy(T[:3, :3]))}}
        data = client.post("/api/ik/solutions", json=body).json()
        assert data["end_effector"] == ee and data["solutions"], data
        reach = robot.ik_context.branch(ee).length_scale
        for s in data["solutions"]:
            F = robot.fkine(np.array(s["q"]), ee)
            assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-6 * reach, (ee, s)
        if data["method"] == "numeric":
            assert "numeric" in data["note"]
