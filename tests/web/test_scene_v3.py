"""The scene for a view that keeps up: geometry once, poses per update, meshes by id
(cacheable, compressed), static files with Cache-Control; collisions in the user's
words with the floor as an option; the kernels' state; examples that open free of
collisions."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from starlette.testclient import TestClient

import acdm
from acdm.robots.serial import Robot
from acdm.web import kernels, scene
from acdm.web.examples import EXAMPLE_POSES, example_pose, list_examples
from tests.web.conftest import EXAMPLES

IMPROV_Q = [0.6, 0.7, 0.0, 1.2, 0.0, 0.8]


def example(client: TestClient, name: str) -> dict[str, Any]:
    data: dict[str, Any] = client.get(f"/api/examples/{name}").json()["robot"]
    return data


def test_geometry_once_and_poses_per_update(client: TestClient) -> None:
    robot = example(client, "improv-6dof")
    geometry = client.post("/api/geometry", json={"robot": robot}).json()
    assert len(geometry["shapes"]) == 12 and geometry["floor"] is True
    labels = {s["label"] for s in geometry["shapes"]}
    assert {"N2 21_body_2", "L3 body 4"} <= labels and not any(":" in t for t in labels)
    assert set(geometry["meshes"]) == {s["mesh"] for s in geometry["shapes"] if s["mesh"]}
    full = client.post("/api/scene", json={"robot": robot, "q": IMPROV_Q})
    slim = client.post("/api/scene", json={"robot": robot, "q": IMPROV_Q, "poses_only": True})
    f, s = full.json(), slim.json()
    assert f["polygons"] == []  # the shapes are sent: never their polygons too
    assert "shapes" not in s and s["polygons"] == []
    assert [r["name"] for r in f["shapes"]] == [r["name"] for r in geometry["shapes"]]
    assert np.allclose(s["shape_poses"], [r["pose"] for r in f["shapes"]])
    assert s["labels"] == f["labels"] and s["axes"] == f["axes"] and s["tool"] == f["tool"]
    assert len(slim.content) < 20_000  # was 873 kB with the polygons
    zipped = client.post("/api/scene", json={"robot": robot, "q": IMPROV_Q,
                                             "poses_only": True},
                         headers={"accept-encoding": "gzip"})
    assert zipped.headers["content-encoding"] == "gzip"


@pytest.mark.parametrize("name", ["delta", "stewart-6ups"])
def test_a_drawing_without_shapes_keeps_its_polygons(client: TestClient, name: str) -> None:
    robot = example(client, name)
    full = client.post("/api/scene", json={"robot": robot}).json()
    slim = client.post("/api/scene", json={"robot": robot, "poses_only": True}).json()
    assert not full["shapes"] and slim["shape_poses"] == []
    assert slim["polygons"] == full["polygons"] and full["polygons"]


def test_label_places_are_those_of_the_picture(client: TestClient) -> None:
    from acdm.viz.robot_plot import robot_scene

    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    assert isinstance(robot, Robot)
    q = np.array(IMPROV_Q)
    with_faces, without = robot_scene(robot, q), robot_scene(robot, q, faces=False)
    assert with_faces.polygons and not without.polygons
    for (p, t), (p2, t2) in zip(with_faces.labels, without.labels, strict=True):
        assert t == t2 and np.allclose(p, p2, atol=1e-9)


def test_mesh_by_id_is_cacheable(client: TestClient) -> None:
    geometry = client.post("/api/geometry", json={"robot": example(client, "improv-6dof")})
    url = next(iter(geometry.json()["meshes"].values()))
    first = client.get(url, headers={"accept-encoding": "gzip"})
    assert first.status_code == 200 and first.headers["content-encoding"] == "gzip"
    assert first.headers["cache-control"].startswith("public, max-age=")
    mesh = first.json()
    assert len(mesh["faces"]) > 10 and max(max(f) for f in mesh["faces"]) < len(mesh["vertices"])
    again = client.get(url, headers={"if-none-match": first.headers["etag"]})
    assert again.status_code == 304 and not again.content
    missing = client.get("/api/mesh/no-such-mesh.stl")
    assert missing.status_code == 404 and "no mesh" in missing.json()["error"]["message"]
    assert client.get("/api/mesh/..%2Fetc").status_code in (404, 422)


def test_static_files_are_cached_and_compressed(client: TestClient) -> None:
    page = client.get("/", headers={"accept-encoding": "gzip"})
    assert page.status_code == 200 and page.headers["cache-control"] == "no-cache"
    assert page.headers["content-encoding"] == "gzip" and page.headers.get("etag")
    again = client.get("/", headers={"if-none-match": page.headers["etag"]})
    assert again.status_code == 304
    script = client.get("/main.js", headers={"accept-encoding": "gzip"})
    assert script.headers["content-encoding"] == "gzip"
    assert script.num_bytes_downloaded < len(script.content) / 2  # sent compressed


def test_collisions_in_the_users_words(client: TestClient) -> None:
    robot = example(client, "torso-two-arms")
    hit = client.post("/api/scene", json={"robot": robot, "q": [0.0] * 7}).json()
    c = hit["collisions"]
    assert c["checked"] and c["in_collision"] and len(c["pairs"]) == 9
    assert {p["text"] for p in c["pairs"]} >= {"R1 housing touches R4 housing"}
    assert all(":" not in p["a_label"] + p["b_label"] for p in c["pairs"])
    assert [[p["a"], p["b"]] for p in c["pairs"]] == c["colliding"]


def test_floor_is_an_option(client: TestClient) -> None:
    robot = example(client, "scara-4dof")  # its tool reaches below its base
    free = client.post("/api/scene", json={"robot": robot}).json()["collisions"]
    assert free["floor"] is False and not free["in_collision"]
    floor = client.post("/api/scene", json={"robot": robot, "floor": True}).json()
    c = floor["collisions"]
    assert c["floor"] is True and c["in_collision"]
    assert ["R4:head", "floor"] in c["colliding"]
    assert "R4 head touches the floor" in {p["text"] for p in c["pairs"]}
    # the base stands on the floor: never reported
    arm = client.post("/api/scene", json={"robot": example(client, "arm-6dof"),
                                          "floor": True}).json()["collisions"]
    assert arm["floor"] is True and not arm["in_collision"]


@pytest.mark.parametrize("name", [e["name"] for e in list_examples(EXAMPLES)])
def test_every_example_opens_collision_free(name: str) -> None:
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    if not isinstance(robot, Robot) or not robot.shape_model.collision():
        return  # closed chains: not checked; no shapes: nothing to hit
    q = np.array(example_pose(name) or np.zeros(robot.dof), dtype=np.float64)
    assert not robot.in_collision(q), robot.collisions(q)


def test_example_poses_are_needed() -> None:
    # zeros would open these in collision: the chosen poses are not decoration
    for name in EXAMPLE_POSES:
        if name == "improv-6dof":
            continue
        robot = acdm.load(EXAMPLES / f"{name}.yaml")
        assert isinstance(robot, Robot) and robot.in_collision(np.zeros(robot.dof))


def test_kernels_state_is_reported(client: TestClient) -> None:
    k = client.get("/api/status").json()["kernels"]
    assert k["state"] in ("ready", "compiling", "numpy")
    assert set(k) == {"state", "done", "total", "elapsed", "expected"}
    assert 0 <= k["done"] <= k["total"]


def test_scene_waits_for_no_compile(monkeypatch: pytest.MonkeyPatch) -> None:
    # while the collision kernels compile, the scene is answered without them
    monkeypatch.setattr(kernels, "collisions_ready", lambda: False)
    robot = acdm.load(EXAMPLES / "torso-two-arms.yaml")
    assert isinstance(robot, Robot)
    c = scene.collision_data(robot, np.zeros(7), floor=True)
    assert c["checked"] is False and c["colliding"] == [] and "compiled" in c["reason"]
    json.dumps(c)


def test_a_robot_files_obstacle_is_named(client: TestClient) -> None:
    robot = example(client, "arm-6dof")
    robot["obstacles"] = [{"name": "table", "shape": "box", "size": [2000, 2000, 100],
                           "pose": {"xyz": [0, 0, 300]}}]
    c = client.post("/api/scene", json={"robot": robot}).json()["collisions"]
    assert c["in_collision"] and any(p["b_label"] == "the obstacle table" for p in c["pairs"])
