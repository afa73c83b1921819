"""The page's downloads open again: a robot file names its catalogs portably (never a
path of the server) and re-opens through the API and through ``acdm check`` from
another folder; URDF and MJCF zips hold every mesh they name (pinocchio and MuJoCo
load them with every shape)."""

from __future__ import annotations

import io
import os
import subprocess
import sys
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from starlette.testclient import TestClient

import acdm
from acdm.catalog.portable import shipped_sets
from acdm.robots.serial import Robot
from acdm.web.api import WebConfig
from acdm.web.config import portable_catalogs
from tests.web.conftest import EXAMPLES, zip_member

Q = [0.6, 0.7, 0.0, 1.2, 0.0, 0.8]


def example(client: TestClient, name: str) -> dict[str, Any]:
    data: dict[str, Any] = client.get(f"/api/examples/{name}").json()["robot"]
    return data


def download(client: TestClient, fmt: str, robot: dict[str, Any]) -> bytes:
    r = client.post(f"/api/export/{fmt}", json={"robot": robot})
    assert r.status_code == 200, r.text
    return r.content


def test_robot_file_names_no_server_path(client: TestClient) -> None:
    # the client's server has a --catalog file (catalog-user.yaml); a robot of built-in
    # types names no catalog at all, and nothing of the server's folders
    text = download(client, "robot", example(client, "arm-6dof")).decode()
    assert "catalogs" not in yaml.safe_load(text)
    assert str(EXAMPLES) not in text and str(Path.home()) not in text
    improv = download(client, "robot", example(client, "improv-6dof")).decode()
    assert yaml.safe_load(improv)["catalogs"] == ["acdm:improv"]  # a shipped set
    assert str(EXAMPLES) not in improv


def test_robot_file_reopens_in_the_page(client: TestClient) -> None:
    robot = example(client, "improv-6dof")
    text = download(client, "robot", robot).decode()
    opened = client.post("/api/open", json={"text": text, "name": "improv-6dof.yaml"})
    assert opened.status_code == 200, opened.text
    again = opened.json()["robot"]
    a = client.post("/api/fk", json={"robot": robot, "q": Q}).json()["tool"]
    b = client.post("/api/fk", json={"robot": again, "q": Q}).json()["tool"]
    assert a.keys() == b.keys()
    for ee in a:
        assert np.allclose(a[ee]["matrix"], b[ee]["matrix"], atol=1e-9)


def test_user_catalog_is_named_by_its_file_name(tmp_path: Path) -> None:
    cfg = WebConfig(catalogs=(EXAMPLES / "catalog-user.yaml",))
    assert portable_catalogs(cfg) == {"catalog-user.yaml": EXAMPLES / "catalog-user.yaml",
                                      **shipped_sets()}


@pytest.mark.parametrize("name", ["improv-6dof", "arm-6dof", "five-bar"])
def test_bundle_opens_with_acdm_check_elsewhere(client: TestClient, tmp_path: Path,
                                                name: str) -> None:
    robot = example(client, name)
    content = download(client, "bundle", robot)
    folder = tmp_path / "unzipped"
    with zipfile.ZipFile(io.BytesIO(content)) as archive:
        archive.extractall(folder)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    file = folder / f"{name}.yaml"
    env = {**os.environ, "PYTHONPATH": str(Path(acdm.__file__).parents[1]),
           "ACDM_KERNELS": "numpy"}
    done = subprocess.run([sys.executable, "-c", "from acdm.cli.main import entry; entry()",
                           "check", str(file)], cwd=elsewhere,
                          env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"ok: robot '{name}'" in done.stdout
    again = acdm.load(file)
    original = acdm.load(EXAMPLES / f"{name}.yaml")
    if isinstance(original, Robot):
        q = np.linspace(0.1, 0.6, original.dof)
        assert isinstance(again, Robot)
        assert np.allclose(again.fkine(q), original.fkine(q), atol=1e-9)


def test_urdf_zip_loads_in_pinocchio(client: TestClient, tmp_path: Path) -> None:
    pin = pytest.importorskip("pinocchio")
    content = download(client, "urdf", example(client, "improv-6dof"))
    with zipfile.ZipFile(io.BytesIO(content)) as archive:
        archive.extractall(tmp_path)
        names = archive.namelist()
    urdf = tmp_path / "improv-6dof.urdf"
    meshes = {line.split('filename="')[1].split('"')[0]
              for line in urdf.read_text().splitlines() if "filename=" in line}
    assert meshes and meshes <= set(names)  # every mesh it names is in the zip
    model, collision, visual = pin.buildModelsFromUrdf(str(urdf), package_dirs=[str(tmp_path)])
    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    assert isinstance(robot, Robot)
    assert model.nq == robot.dof
    assert visual.ngeoms == len(robot.shape_model.visual()) == 12
    assert collision.ngeoms == len(robot.shape_model.collision()) == 12


def test_mjcf_zip_loads_in_mujoco(client: TestClient, tmp_path: Path) -> None:
    mujoco = pytest.importorskip("mujoco")
    content = download(client, "mjcf", example(client, "improv-6dof"))
    with zipfile.ZipFile(io.BytesIO(content)) as archive:
        archive.extractall(tmp_path)
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "improv-6dof.xml"))
    robot = acdm.load(EXAMPLES / "improv-6dof.yaml")
    assert isinstance(robot, Robot)
    shapes = len(robot.shape_model.visual()) + len(robot.shape_model.collision())
    assert model.ngeom == shapes == 24 and model.nq == robot.dof
    assert model.nmesh == 6  # every mesh named is there, or MuJoCo refuses the file


def test_closed_chain_mjcf_zip_loads(client: TestClient, tmp_path: Path) -> None:
    mujoco = pytest.importorskip("mujoco")
    text = zip_member(download(client, "mjcf", example(client, "five-bar")), ".xml")
    (tmp_path / "five-bar.xml").write_text(text)
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "five-bar.xml"))
    assert model.neq >= 1  # the weld closing the loop


@pytest.mark.parametrize("name", [e.stem for e in sorted(EXAMPLES.glob("*.yaml"))
                                  if "expression:" in e.read_text(encoding="utf-8")])
def test_every_example_download_reopens(client: TestClient, name: str) -> None:
    robot = example(client, name)
    text = download(client, "robot", robot).decode()
    assert str(EXAMPLES) not in text
    assert not any(os.path.isabs(c) for c in yaml.safe_load(text).get("catalogs", []))
    opened = client.post("/api/open", json={"text": text, "name": f"{name}.yaml"})
    assert opened.status_code == 200, opened.text
    a = client.post("/api/model", json={"robot": robot}).json()
    b = client.post("/api/model", json={"robot": opened.json()["robot"]}).json()
    assert (a["canonical"], a["dof"], a["joints"]) == (b["canonical"], b["dof"], b["joints"])
    fa = client.post("/api/fk", json={"robot": robot}).json()["tool"]
    fb = client.post("/api/fk", json={"robot": opened.json()["robot"]}).json()["tool"]
    for ee in fa:
        assert np.allclose(fa[ee]["matrix"], fb[ee]["matrix"], atol=1e-9)


def test_a_user_catalog_robot_round_trips(client: TestClient, tmp_path: Path) -> None:
    # the server's --catalog file (catalog-user.yaml) defines Type4
    robot = {"name": "mine", "units": {"length": "mm"}, "expression": "R1 · R2",
             "modules": {"R1": {"type": "Type4"}, "R2": {"type": "Type1"}}}
    text = download(client, "robot", robot).decode()
    assert yaml.safe_load(text)["catalogs"] == ["catalog-user.yaml"]
    assert client.post("/api/open", json={"text": text, "name": "mine.yaml"}).status_code == 200
    with zipfile.ZipFile(io.BytesIO(download(client, "bundle", robot))) as archive:
        assert sorted(archive.namelist()) == ["catalog-user.yaml", "mine.yaml"]
        archive.extractall(tmp_path)
    again = acdm.load(tmp_path / "mine.yaml")
    assert isinstance(again, Robot) and again.instances[0].module_type is not None
    assert again.instances[0].module_type.name == "Type4"
