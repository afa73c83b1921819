"""The endpoints for closed chains (model with both mobility counts, assembly by
continuity, assembly modes, FK, IK, MJCF), trees (each end effector), the example menu
and robot files opened in the page."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from starlette.testclient import TestClient

import acdm
from acdm.io.export_tree import matrix_to_rpy
from acdm.robots.closed import ParallelRobot
from tests.web.conftest import EXAMPLES, zip_member


def mapping(name: str) -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text("utf-8"))
    return data


def ok(response: Any) -> dict[str, Any]:
    assert response.status_code == 200, response.text[:400]
    data: dict[str, Any] = response.json()
    return data


@pytest.mark.parametrize(("name", "mobility"), [("five-bar", 2), ("stewart-6ups", 6),
                                                ("delta", 3)])
def test_closed_model_gives_both_mobility_counts(client: TestClient, name: str,
                                                 mobility: int) -> None:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, ParallelRobot)
    data = ok(client.post("/api/model", json={"robot": mapping(name)}))
    m = robot.mobility()
    assert data["kind"] == "closed chain" and data["dof"] == robot.dof
    assert [j["name"] for j in data["joints"]] == list(robot.actuated)
    assert data["mobility"]["grubler"]["mobility"] == m.grubler.mobility == mobility
    assert data["mobility"]["rank"]["mobility"] == m.rank.mobility == mobility  # type: ignore[union-attr]
    assert data["mobility"]["grubler"]["formula"] == m.grubler.formula()
    assert np.allclose(data["home"]["q"], robot.home().q)


def test_closed_scene_follows_the_assembly_shown(client: TestClient) -> None:
    robot = acdm.load(EXAMPLES / "five-bar.yaml")
    assert isinstance(robot, ParallelRobot)
    home = ok(client.post("/api/scene", json={"robot": mapping("five-bar")}))
    a = home["assembly"]
    assert a["success"] and np.allclose(a["q"], robot.home().q)
    q = np.array(home["q"]) + np.array([0.05, -0.05])
    moved = ok(client.post("/api/scene", json={"robot": mapping("five-bar"), "q": q.tolist(),
                                               "q_full": a["q"]}))
    b = moved["assembly"]
    assert b["success"] and np.allclose(moved["q"], q)
    # the loops close: FK of the full q drawn puts both leg ends on the platform
    frames = robot.fkine_all(np.array(b["q"]))
    names = [i.name for i in robot.instances]
    assert np.allclose(frames[names.index("R5") + 1][:3, 3],
                       frames[names.index("L9") + 1][:3, 3], atol=1e-6)
    # same assembly mode: of every mode at the new values, the one nearest the pose shown
    modes = robot.fkine(q, seeds=12).modes
    assert len(modes) >= 2
    gaps = [np.linalg.norm(m.platform[:3, 3] - a["platform"]["xyz"]) for m in modes]
    assert np.allclose(b["platform"]["xyz"], modes[int(np.argmin(gaps))].platform[:3, 3],
                       atol=1e-6)
    sticks = {tuple(np.round(p, 6)) for s in moved["sticks"] for p in s["points"]}
    assert tuple(np.round(frames[names.index("R3") + 1][:3, 3], 6)) in sticks


def test_a_move_past_the_assemblable_range_keeps_the_mode_shown(client: TestClient) -> None:
    """stacked-3rpr moved past where it can be assembled (joint D5 +37.8 mm from home):
    the move is answered from the assembly shown alone, the last assembly kept, the
    reason says so; no search of every mode on a move (Find modes, ``search``, does
    that, and finds none there either)."""
    robot = acdm.load(EXAMPLES / "stacked-3rpr.yaml")
    assert isinstance(robot, ParallelRobot)
    home = robot.home()
    q = home.q_actuated.copy()
    q[1] += 50 * np.sin(16 / 4)
    body = {"robot": mapping("stacked-3rpr"), "q": q.tolist(), "q_full": home.q.tolist()}
    moved = ok(client.post("/api/scene", json=body))["assembly"]
    assert not moved["success"] and "not from the assembly mode shown" in moved["reason"]
    assert np.allclose(moved["q"], home.q)  # the last assembly is kept
    assert not robot.fkine(q, seeds=0, q0=home.q).success
    searched = ok(client.post("/api/scene", json={**body, "search": True}))["assembly"]
    assert not searched["success"] and "mode shown" not in searched["reason"]
    # a move within the range follows the mode shown
    q[1] = home.q_actuated[1] + 50 * np.sin(8 / 4)
    near = ok(client.post("/api/scene", json={**body, "q": q.tolist()}))["assembly"]
    assert near["success"] and robot.fkine(q, seeds=0, q0=home.q).success


def test_assembly_modes_are_found_and_selectable(client: TestClient) -> None:
    body = {"robot": mapping("five-bar"), "search": True}
    found = ok(client.post("/api/scene", json=body))["assembly"]
    assert found["success"] and len(found["modes"]) >= 2
    platforms = [m["platform"]["xyz"] for m in found["modes"]]
    second = ok(client.post("/api/scene", json={**body, "mode": 1}))["assembly"]
    assert second["mode"] == 1 and np.allclose(second["platform"]["xyz"], platforms[1])
    assert not np.allclose(platforms[0], platforms[1])
    bad = client.post("/api/scene", json={**body, "mode": 40})
    assert bad.status_code == 422 and "does not exist" in bad.json()["error"]["message"]


def test_closed_fk_and_ik_agree_with_the_library(client: TestClient) -> None:
    robot = acdm.load(EXAMPLES / "stewart-6ups.yaml")
    assert isinstance(robot, ParallelRobot)
    home = robot.home()
    q = home.q_actuated + 20.0
    fk = robot.fkine(q, q0=home.q, seeds=0)
    assert fk.success
    got = ok(client.post("/api/fk", json={"robot": mapping("stewart-6ups"), "q": q.tolist(),
                                          "q_full": home.q.tolist()}))
    assert got["success"] and np.allclose(got["platform"]["matrix"], fk.platform, atol=1e-6)
    T = fk.pose
    target = {"xyz": T[:3, 3].tolist(), "rpy": list(matrix_to_rpy(T[:3, :3]))}
    ik = ok(client.post("/api/ik", json={"robot": mapping("stewart-6ups"), "target": target,
                                         "q_full": home.q.tolist()}))
    assert ik["success"] and np.allclose(ik["q"], q, atol=1e-5)
    assert np.allclose(ik["reached"]["matrix"], T, atol=1e-5)


def test_closed_chain_mjcf_and_urdf_refusal(client: TestClient) -> None:
    robot = acdm.load(EXAMPLES / "five-bar.yaml")
    mjcf = client.post("/api/export/mjcf", json={"robot": mapping("five-bar")})
    assert mjcf.status_code == 200
    text = zip_member(mjcf.content, ".xml")
    assert text == robot.to_mjcf() and "<weld" in text
    urdf = client.post("/api/export/urdf", json={"robot": mapping("five-bar")})
    assert urdf.status_code == 422 and "URDF" in urdf.json()["error"]["message"]


def test_tree_ik_and_symbolic_for_each_end_effector(client: TestClient) -> None:
    robot = acdm.load(EXAMPLES / "torso-two-arms.yaml")
    q = np.linspace(0.1, 0.5, robot.dof)
    for ee in robot.end_effectors:
        T = robot.fkine(q, ee)
        target = {"xyz": T[:3, 3].tolist(), "rpy": list(matrix_to_rpy(T[:3, :3]))}
        data = ok(client.post("/api/ik", json={"robot": mapping("torso-two-arms"),
                                               "target": target, "end_effector": ee}))
        assert data["success"] and data["end_effector"] == ee
        assert np.allclose(robot.fkine(np.array(data["q"]), ee), T, atol=1e-5)
        sym = ok(client.post("/api/symbolic", json={"robot": mapping("torso-two-arms"),
                                                    "end_effector": ee, "part": "A"}))
        assert sym["end_effector"] == ee
        assert [e["instance"] for e in sym["equations"]][-1] == ee
    bad = client.post("/api/ik", json={"robot": mapping("torso-two-arms"),
                                       "target": {"xyz": [0, 0, 0]}, "end_effector": "R9"})
    message = bad.json()["error"]["message"]
    assert bad.status_code == 422 and all(ee in message for ee in robot.end_effectors)
    assert "end_effector=" not in message


def robot_files() -> list[str]:
    return sorted(p.stem for p in EXAMPLES.glob("*.yaml")
                  if "expression" in (yaml.safe_load(p.read_text("utf-8")) or {}))


def test_the_example_menu_lists_every_robot_file(client: TestClient) -> None:
    data = ok(client.get("/api/examples"))
    assert [e["name"] for e in data["examples"]] == robot_files()
    assert all(e["title"] for e in data["examples"])
    assert client.get("/api/examples/catalog-user").status_code == 422
    assert client.get("/api/examples/..%2F..%2Fetc%2Fpasswd").status_code in (404, 422)


@pytest.mark.parametrize("name", robot_files())
def test_every_example_opens_in_the_page(client: TestClient, name: str) -> None:
    robot = ok(client.get(f"/api/examples/{name}"))["robot"]
    catalogs = robot.get("catalogs", [])
    types = ok(client.get("/api/catalog", params={"catalogs": catalogs}))["types"]
    bound = {b["type"] for b in robot["modules"].values() if "type" in b}
    assert bound <= {t["name"] for t in types}
    model = ok(client.post("/api/model", json={"robot": robot}))
    scene = ok(client.post("/api/scene", json={"robot": robot}))
    assert model["name"] == robot["name"]
    assert scene["shapes"] or scene["polygons"] or scene["sticks"]


def test_a_robot_file_opened_in_the_page(client: TestClient) -> None:
    text = (EXAMPLES / "scara-4dof.yaml").read_text("utf-8")
    data = ok(client.post("/api/open", json={"text": text, "name": "scara-4dof.yaml"}))
    assert data["robot"] == mapping("scara-4dof")
    broken = text.replace("modules:", "modules: [", 1)
    err = client.post("/api/open", json={"text": broken, "name": "mine.yaml"})
    assert err.status_code == 422
    assert err.json()["error"]["line"] is not None and "mine.yaml" in err.json()["error"][
        "message"]
    other = client.post("/api/open", json={"text": "a: 1\n", "name": "x.yaml"})
    assert other.status_code == 422 and "not a robot file" in other.json()["error"]["message"]
    named = dict(mapping("scara-4dof"), catalogs=["/etc/passwd"])
    refused = client.post("/api/open", json={"text": yaml.safe_dump(named), "name": "y.yaml"})
    assert refused.status_code == 422 and "cannot name" in refused.json()["error"]["message"]


def test_the_first_robot_is_an_arm_free_of_collisions(client: TestClient) -> None:
    from acdm.web.api import DEFAULT_ROBOT
    from acdm.web.examples import DEFAULT_EXAMPLE, DEFAULT_EXAMPLE_Q

    data = ok(client.get(f"/api/examples/{DEFAULT_EXAMPLE}"))
    assert data["q"] == list(DEFAULT_EXAMPLE_Q)
    robot = acdm.load(EXAMPLES / f"{DEFAULT_EXAMPLE}.yaml")
    q = np.array(DEFAULT_EXAMPLE_Q)
    assert robot.dof == 6 and not any(c.colliding for c in robot.collisions(q))
    tool = robot.fkine(q)[:3, 3]
    assert np.hypot(tool[0], tool[1]) > 300  # it reaches out: not a tower
    fallback = acdm.load(DEFAULT_ROBOT)  # without an example folder
    example = acdm.load(Path(EXAMPLES / "arm-6dof.yaml"))
    assert np.allclose(fallback.fkine(np.zeros(6)), example.fkine(np.zeros(6)))
    assert not any(c.colliding for c in fallback.collisions(np.zeros(6)))
