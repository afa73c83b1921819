"""Every JSON endpoint of the web configurator, with good and bad input."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
import yaml
from starlette.testclient import TestClient

from acdm.algebra import parse, to_unicode
from acdm.io.robot_file import load_description
from acdm.robot import Robot
from acdm.symbolic.latex import matrix_latex
from acdm.viz.robot_plot import robot_scene
from acdm.web.api import Limits, WebConfig
from acdm.web.server import create_app
from tests.kinematics.paper import table2
from tests.symbolic.chains import chain_mapping
from tests.web.conftest import EXAMPLES, local_client, paper_mapping, zip_member


def paper_robot() -> Robot:
    return Robot(load_description(paper_mapping()))


def post(client: TestClient, path: str, body: Any) -> Any:
    return client.post(path, json=body)


def error_of(response: Any, status: int) -> dict[str, Any]:
    assert response.status_code == status, response.text
    err: dict[str, Any] = response.json()["error"]
    assert err["message"]
    return err


# -- parse ---------------------------------------------------------------------------------

@pytest.mark.parametrize("text", ["R1 · R2 · R3 · R4 · R5 · R6", "R1·(R2×R3)·L4 + D5",
                                  "w = R5 × R6\nR1 · w"])
def test_parse_gives_canonical_form_and_dof(client: TestClient, text: str) -> None:
    data = post(client, "/api/parse", {"expression": text}).json()
    expr = parse(text)
    assert data["ok"] and data["canonical"] == to_unicode(expr) and data["dof"] == expr.dof
    assert len(data["terms"]) == len({t["name"] for t in data["terms"]}) >= expr.dof
    assert {t["kind"] for t in data["terms"]} <= {"R", "D", "L", "N"}


@pytest.mark.parametrize(("text", "line", "column"), [
    ("R1 · R2)", 1, 8), ("R1 · (R2", 1, 6), ("R1 ·\nR2 · · R3", 2, 6), ("R1 • R2", 1, 4)])
def test_parse_error_has_line_and_column(client: TestClient, text: str, line: int,
                                         column: int) -> None:
    response = post(client, "/api/parse", {"expression": text})
    assert response.status_code == 200
    data = response.json()
    assert data["ok"] is False
    assert (data["error"]["line"], data["error"]["column"]) == (line, column)
    assert data["error"]["message"] and isinstance(data["error"]["expected"], list)


# -- catalog and initial robot --------------------------------------------------------------

def test_catalog_has_builtin_and_user_types(client: TestClient) -> None:
    types = {t["name"]: t for t in client.get("/api/catalog").json()["types"]}
    assert types["Type1"]["builtin"] and types["Type1"]["rated_torque_Nm"] > 0
    assert types["Type4"]["builtin"] is False and types["Type4"]["rated_torque_Nm"] == 900


def test_initial_is_the_file(client: TestClient) -> None:
    data = client.get("/api/initial").json()
    assert data["robot"] == paper_mapping()
    assert data["limits"]["body_bytes"] == Limits().body_bytes


# -- model, FK, scene -----------------------------------------------------------------------

def test_model_gives_table_2(client: TestClient) -> None:
    data = post(client, "/api/model", {"robot": paper_mapping()}).json()
    assert data["dof"] == 6
    rows = data["dh"]["R6"]["rows"]
    for row, (alpha, a, theta, d) in zip(rows, table2(), strict=True):
        assert row["alpha"] == pytest.approx(float(alpha), abs=1e-12)
        assert row["a"] == pytest.approx(float(a), abs=1e-9)
        assert row["theta"] == pytest.approx(float(theta), abs=1e-12)
        assert row["d"] == pytest.approx(float(d), abs=1e-9)
    assert [j["name"] for j in data["joints"]] == ["R1", "R2", "R3", "R4", "R5", "R6"]
    assert all(j["lower"] < 0 < j["upper"] for j in data["joints"])


def test_fk_and_scene_tool_is_fkine(client: TestClient) -> None:
    q = [0.3, -0.4, 0.5, 0.2, -0.1, 0.7]
    expected = paper_robot().fkine(np.array(q))
    for path in ("/api/fk", "/api/scene"):
        tool = post(client, path, {"robot": paper_mapping(), "q": q}).json()["tool"]["R6"]
        assert np.allclose(tool["matrix"], expected, atol=1e-9)
        assert np.allclose(tool["xyz"], expected[:3, 3], atol=1e-9)


def test_scene_is_robot_scene(client: TestClient) -> None:
    mapping = yaml.safe_load((EXAMPLES / "arm-6dof.yaml").read_text(encoding="utf-8"))
    q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    data = post(client, "/api/scene", {"robot": mapping, "q": q}).json()
    scene = robot_scene(Robot(load_description(mapping)), np.array(q))
    # the page draws the shapes themselves: their polygons are not sent beside them
    assert scene.polygons and data["shapes"] and data["polygons"] == []
    assert len(data["axes"]) == 6 and len(data["frames"]) == len(scene.frames)
    for got, F in zip(data["frames"], scene.frames, strict=True):
        assert np.allclose(got, F)
    for got, (p, text) in zip(data["labels"], scene.labels, strict=True):
        assert got["text"] == text and np.allclose(got["position"], p)


def test_tree_robot_has_every_end_effector(client: TestClient) -> None:
    mapping = yaml.safe_load((EXAMPLES / "torso-two-arms.yaml").read_text(encoding="utf-8"))
    robot = Robot(load_description(mapping))
    data = post(client, "/api/model", {"robot": mapping}).json()
    assert set(data["dh"]) == set(robot.end_effectors) and len(robot.end_effectors) == 2
    tools = post(client, "/api/fk", {"robot": mapping}).json()["tool"]
    for ee in robot.end_effectors:
        assert np.allclose(tools[ee]["matrix"], robot.fkine(np.zeros(robot.dof), ee))


# -- symbolic, torque, IK -------------------------------------------------------------------

def test_symbolic_is_the_library_latex(client: TestClient) -> None:
    data = post(client, "/api/symbolic", {"robot": paper_mapping()}).json()
    model = paper_robot().symbolic()
    assert [e["name"] for e in data["equations"]] == [f"A_{{{i}}}" for i in range(1, 7)] + ["T"]
    assert data["equations"][-1]["latex"] == matrix_latex(model.T)
    assert data["form"] == "matrix" and len(data["factors"]) == 1


def test_symbolic_of_a_long_chain_is_factored_and_parts_come_apart(client: TestClient) -> None:
    mapping = chain_mapping("side", 24)
    first = post(client, "/api/symbolic", {"robot": mapping, "part": "A"}).json()
    assert [e["name"] for e in first["equations"]] == [f"A_{{{i}}}" for i in range(1, 25)]
    assert "factors" not in first
    then = post(client, "/api/symbolic", {"robot": mapping, "part": "T"}).json()
    model = Robot(load_description(mapping)).symbolic()
    assert [e["name"] for e in then["equations"]] == ["T"] and then["form"] == "factored"
    assert [f["latex"] for f in then["factors"]] == [matrix_latex(f.matrix)
                                                     for f in model.factors]
    assert then["equations"][0]["latex"] == " ".join(f["latex"] for f in then["factors"])
    assert then["factors"][0]["product"] == r"A_{1} \cdots A_{7}"


def test_torque_marks_failing_joints(client: TestClient) -> None:
    q = [0.0, -np.pi / 2, 0.0, 0.0, 0.0, 0.0]  # arm stretched out horizontally
    light = post(client, "/api/torque", {"robot": paper_mapping(), "q": q}).json()
    heavy = post(client, "/api/torque", {"robot": paper_mapping(), "q": q,
                                         "payload_kg": 200.0}).json()
    from acdm.dynamics.bodies import Payload

    report = paper_robot().torque_report(np.array(q), payload=Payload(200.0))
    assert heavy["failing"] == list(report.failing) and heavy["failing"]
    assert heavy["ok"] is False and light["ok"] is True
    statuses = {j["name"]: j["status"] for j in heavy["joints"]}
    assert all(statuses[n] in ("over rated", "over peak") for n in heavy["failing"])


def test_ik_reaches_a_reachable_target(client: TestClient) -> None:
    robot = paper_robot()
    T = robot.fkine(np.array([0.4, 0.3, -0.5, 0.6, 0.2, -0.3]))
    from acdm.io.export_tree import matrix_to_rpy

    target = {"xyz": T[:3, 3].tolist(), "rpy": list(matrix_to_rpy(T[:3, :3]))}
    data = post(client, "/api/ik", {"robot": paper_mapping(), "target": target}).json()
    assert data["success"] is True
    assert np.allclose(robot.fkine(np.array(data["q"])), T, atol=1e-5)
    assert np.allclose(data["reached"]["matrix"], T, atol=1e-5)


def test_ik_says_so_when_out_of_reach(client: TestClient) -> None:
    target = {"xyz": [5000.0, 0.0, 0.0], "rpy": [0.0, 0.0, 0.0]}
    response = post(client, "/api/ik", {"robot": paper_mapping(), "target": target})
    assert response.status_code == 200
    data = response.json()
    assert data["success"] is False and data["err_pos"] > 1000 and data["reason"]


# -- downloads ------------------------------------------------------------------------------

def test_exports(client: TestClient) -> None:
    robot = paper_robot()
    r = post(client, "/api/export/robot", {"robot": paper_mapping()})
    assert "paper-6dof.yaml" in r.headers["content-disposition"]
    again = Robot(load_description(yaml.safe_load(r.text)))
    q = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    assert np.allclose(again.fkine(q), robot.fkine(q))
    urdf = post(client, "/api/export/urdf", {"robot": paper_mapping()})
    assert urdf.headers["content-type"] == "application/zip"
    assert zip_member(urdf.content, ".urdf") == robot.to_urdf()
    mjcf = post(client, "/api/export/mjcf", {"robot": paper_mapping()})
    assert zip_member(mjcf.content, ".xml") == robot.to_mjcf()
    report = post(client, "/api/export/report", {"robot": paper_mapping()})
    assert report.headers["content-type"].startswith("text/markdown")
    assert "paper-6dof" in report.text


@pytest.mark.parametrize("name", ["delta-parallelograms", "arm-parallel-wrist"])
def test_exports_of_closed_chains(client: TestClient, name: str) -> None:
    import acdm
    from acdm.robots.closed import ParallelRobot

    mapping = yaml.safe_load((EXAMPLES / f"{name}.yaml").read_text(encoding="utf-8"))
    robot = acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(robot, ParallelRobot)
    mjcf = zip_member(post(client, "/api/export/mjcf", {"robot": mapping}).content, ".xml")
    assert mjcf == robot.to_mjcf() and "<weld" in mjcf
    again = acdm.load(yaml.safe_load(post(client, "/api/export/robot", {"robot": mapping}).text))
    assert isinstance(again, ParallelRobot) and again.actuated == robot.actuated
    assert np.abs(again.home().platform - robot.home().platform).max() <= 1e-9
    assert again.to_mjcf().split("-->", 1)[1] == robot.to_mjcf().split("-->", 1)[1]
    report = post(client, "/api/export/report", {"robot": mapping})
    assert report.status_code == 200 and "closed chain" in report.text
    urdf = client.post("/api/export/urdf", json={"robot": mapping})
    assert urdf.status_code == 422 and "URDF holds kinematic trees only" in urdf.text
    view = client.post("/api/model", json={"robot": mapping})  # and the page shows it
    assert view.status_code == 200 and view.json()["kind"] == "closed chain"


# -- bad input ------------------------------------------------------------------------------

def raw(client: TestClient, path: str, body: bytes) -> Any:
    return client.post(path, content=body, headers={"content-type": "application/json"})


@pytest.mark.parametrize(("body", "words"), [
    (b'{"expression": ', "malformed JSON at line 1"),
    (b'{"expression": "R1"', "malformed JSON"),
    (b"\xff\xfe", "UTF-8"),
    (b'{"robot": {}, "q": [NaN]}', "NaN"),
    (b'{"robot": {}, "q": [Infinity]}', "Infinity"),
    (b'{"robot": {}, "q": [-Infinity]}', "Infinity"),
    (b'{"robot": {}, "q": [1e999]}', "overflows"),
    (b"[" * 30000, "JSON"),
])
def test_bad_json_is_400(client: TestClient, body: bytes, words: str) -> None:
    assert words in error_of(raw(client, "/api/fk", body), 400)["message"]


def test_huge_body_is_413(client: TestClient) -> None:
    big = json.dumps({"expression": "R1 · " * 20000}).encode()
    assert "bytes" in error_of(raw(client, "/api/parse", big), 413)["message"]

    def chunks() -> Any:  # no content-length: counted while reading
        for _ in range(100):
            yield b" " * 1024

    response = client.post("/api/parse", content=chunks(),
                           headers={"content-type": "application/json"})
    assert response.status_code == 413


@pytest.mark.parametrize(("path", "body", "words"), [
    ("/api/parse", {"expression": "R1 · " * 500}, "at most 2000 characters"),
    ("/api/parse", {}, "expression: Field required"),
    ("/api/parse", {"expression": 5}, "expression"),
    ("/api/parse", {"expression": "R1", "extra": 1}, "extra"),
    ("/api/fk", {"robot": "R1"}, "robot"),
    ("/api/fk", {"robot": {}, "q": list(range(100))}, "q"),
    ("/api/torque", {"robot": {}, "payload_kg": -1}, "payload_kg"),
    ("/api/torque", {"robot": {}, "com": [1, 2]}, "com"),
    ("/api/ik", {"robot": {}, "target": {"xyz": [1, 2]}}, "target.xyz"),
    ("/api/export/pdf", {"robot": {}}, "fmt"),
])
def test_invalid_fields_are_422(client: TestClient, path: str, body: Any, words: str) -> None:
    assert words in error_of(post(client, path, body), 422)["message"]


def with_modules(**changes: Any) -> dict[str, Any]:
    mapping = paper_mapping()
    mapping.update(changes)
    return mapping


@pytest.mark.parametrize(("robot", "words"), [
    (with_modules(expression="R1 · R2)"), "unmatched ')'"),
    (with_modules(modules={"R1": {"type": "Nope"}, "R2": {"type": "Type1"}, "R3": {},
                           "R4": {}, "R5": {}, "R6": {}}), "Nope"),
    (with_modules(catalogs=["/etc/passwd"]), "cannot name the catalog file '/etc/passwd'"),
    (with_modules(catalogs="x"), "catalogs must be a list"),
    (with_modules(expression="R1 · " * 450 + "R2"), "at most 2000"),
    ({"modules": {}}, "expression"),
])
def test_bad_robots_are_422(client: TestClient, robot: dict[str, Any], words: str) -> None:
    assert words in error_of(post(client, "/api/model", {"robot": robot}), 422)["message"]


def test_download_name_is_safe(client: TestClient) -> None:
    r = post(client, "/api/export/urdf", {"robot": with_modules(name='a"b\nc é/..')})
    assert r.status_code == 200
    assert r.headers["content-disposition"] == 'attachment; filename="a_b_c-urdf.zip"'


def test_wrong_q_length_is_422(client: TestClient) -> None:
    err = error_of(post(client, "/api/fk", {"robot": paper_mapping(), "q": [1, 2]}), 422)
    assert "6 joints" in err["message"]


def test_computation_time_is_bounded(warmed: None) -> None:
    app = create_app(WebConfig(limits=Limits(seconds=0.05)))
    mapping = chain_mapping("side", 32)  # about a second: T of 32 joints and its LaTeX
    with local_client(app) as c:
        err = error_of(post(c, "/api/symbolic", {"robot": mapping}), 503)
    assert "longer than 0.05 s" in err["message"]


def test_openapi_documents_every_endpoint(client: TestClient) -> None:
    spec = client.get("/openapi.json").json()
    paths = set(spec["paths"])
    assert {"/api/parse", "/api/catalog", "/api/initial", "/api/model", "/api/fk",
            "/api/scene", "/api/symbolic", "/api/torque", "/api/ik",
            "/api/export/{fmt}"} <= paths
    assert "ParseRequest" in spec["components"]["schemas"]


def test_page_is_served(client: TestClient) -> None:
    page = client.get("/")
    assert page.status_code == 200 and 'src="main.js"' in page.text
    assert client.get("/main.js").status_code == 200
    assert client.get("/api/nothing").status_code == 404


def test_scene_gives_the_shapes_and_the_collisions(client: TestClient) -> None:
    robot = paper_robot()
    q = [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
    data = post(client, "/api/scene", {"robot": paper_mapping(), "q": q}).json()
    shapes = robot.shape_model.visual()
    poses = robot.shape_model.world_poses(robot.model, np.array(q), shapes)
    assert [s["name"] for s in data["shapes"]] == [s.name for s in shapes] and shapes
    for got, s, T in zip(data["shapes"], shapes, poses, strict=True):
        assert got["kind"] == s.shape.kind == "box" and got["dims"] == list(s.shape.dims)
        assert np.allclose(got["pose"], T) and got["mesh"] is None
    contacts = robot.collisions(np.array(q))
    assert data["collisions"]["in_collision"] is any(c.colliding for c in contacts) is False
    assert data["collisions"]["colliding"] == []
    folded = [0.0, 2.6, 2.8, 0.0, 0.0, 0.0]
    bad = post(client, "/api/scene", {"robot": paper_mapping(), "q": folded}).json()
    contacts = robot.collisions(np.array(folded))
    assert bad["collisions"]["in_collision"] and any(c.colliding for c in contacts)
    assert sorted(map(sorted, bad["collisions"]["colliding"])) == sorted(
        sorted((c.a, c.b)) for c in contacts if c.colliding)


def test_meshes_of_a_module_set(warmed: None) -> None:
    from acdm.cli.serve_cmd import initial_state

    robot_file = EXAMPLES / "improv-6dof.yaml"
    initial, catalogs = initial_state(str(robot_file), [])
    app = create_app(WebConfig(catalogs=tuple(catalogs), initial=initial,
                               limits=Limits(seconds=60.0)))
    mapping = dict(initial)  # the page's robot: the server holds the catalogs
    with local_client(app) as c:
        scene = post(c, "/api/scene", {"robot": mapping}).json()
        meshes = post(c, "/api/meshes", {"robot": mapping}).json()["meshes"]
    ids = {s["mesh"] for s in scene["shapes"] if s["mesh"] is not None}
    assert ids and ids == set(meshes)
    assert {s["kind"] for s in scene["shapes"]} == {"mesh", "cylinder", "sphere"}
    for s in scene["shapes"]:
        if s["mesh"] is None:
            continue
        m = meshes[s["mesh"]]
        assert 0 < len(m["faces"]) <= 1500
        assert np.asarray(m["faces"]).max() < len(m["vertices"])
    # No file path reaches the page: meshes are named by their file name and a hash.
    assert not any("/" in i for i in ids)
