"""The page's plain robot-file download of a robot of a shipped module set names the set
portably (``acdm:improv``): copied alone to another folder it passes ``acdm check`` and
opens again in the page as the same robot (expression, FK); the bundle zip then needs
no copy of the set."""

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
from acdm.algebra import parse
from acdm.robots.serial import Robot
from tests.web.conftest import EXAMPLES

CASES = [("improv-6dof", "acdm:improv", [0.6, 0.7, 0.0, 1.2, 0.0, 0.8]),
         ("primitives-5dof", "acdm:geometric-primitives", [0.0, 30.0, 0.0, -0.5, 0.0])]


def _download(client: TestClient, fmt: str, robot: dict[str, Any]) -> bytes:
    r = client.post(f"/api/export/{fmt}", json={"robot": robot})
    assert r.status_code == 200, r.text
    return r.content


@pytest.mark.parametrize(("name", "portable", "q"), CASES)
def test_plain_robot_file_alone_opens_everywhere(client: TestClient, tmp_path: Path,
                                                 name: str, portable: str,
                                                 q: list[float]) -> None:
    robot: dict[str, Any] = client.get(f"/api/examples/{name}").json()["robot"]
    text = _download(client, "robot", robot).decode()
    data = yaml.safe_load(text)
    assert data["catalogs"] == [portable]
    assert "beside it" not in text  # nothing else is needed
    alone = tmp_path / "alone"
    alone.mkdir()
    file = alone / f"{name}.yaml"
    file.write_text(text, encoding="utf-8")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    env = {**os.environ, "PYTHONPATH": str(Path(acdm.__file__).parents[1]),
           "ACDM_KERNELS": "numpy", "ACDM_CACHE_DIR": "off"}
    done = subprocess.run([sys.executable, "-c", "from acdm.cli.main import entry; entry()",
                           "check", str(file)], cwd=elsewhere, env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stdout + done.stderr
    assert f"ok: robot '{name}'" in done.stdout
    # the same robot in the page: opened from the text, equal expression and FK
    opened = client.post("/api/open", json={"text": text, "name": file.name})
    assert opened.status_code == 200, opened.text
    again = opened.json()["robot"]
    assert again["catalogs"] == [portable]
    assert parse(again["expression"]) == parse(robot["expression"])  # L¹ is L1
    a = client.post("/api/fk", json={"robot": robot, "q": q}).json()["tool"]
    b = client.post("/api/fk", json={"robot": again, "q": q}).json()["tool"]
    assert a.keys() == b.keys() and a
    for ee in a:
        assert np.allclose(a[ee]["matrix"], b[ee]["matrix"], atol=1e-9)
    # and through the library, from the file alone
    loaded, original = acdm.load(file), acdm.load(EXAMPLES / f"{name}.yaml")
    assert isinstance(loaded, Robot) and isinstance(original, Robot)
    assert np.allclose(loaded.fkine(np.array(q)), original.fkine(np.array(q)), atol=1e-9)


def test_bundle_holds_no_copy_of_a_shipped_set(client: TestClient) -> None:
    robot = client.get("/api/examples/improv-6dof").json()["robot"]
    with zipfile.ZipFile(io.BytesIO(_download(client, "bundle", robot))) as archive:
        assert archive.namelist() == ["improv-6dof.yaml"]


@pytest.mark.parametrize(("name", "portable", "q"), CASES)
def test_files_written_before_the_portable_names_still_open(client: TestClient, name: str,
                                                            portable: str,
                                                            q: list[float]) -> None:
    """A robot file the page wrote before the portable names named the set relative to
    the examples folder (``modules/improv/modules.json``): the page opens it as the
    same set, and its FK is that of the example."""
    robot: dict[str, Any] = client.get(f"/api/examples/{name}").json()["robot"]
    assert robot["catalogs"] == [portable]
    folder = portable.removeprefix("acdm:")
    old = {**robot, "catalogs": [f"modules/{folder}/modules.json"]}
    text = yaml.safe_dump(old, sort_keys=False)
    opened = client.post("/api/open", json={"text": text, "name": f"{name}.yaml"})
    assert opened.status_code == 200, opened.text
    # downloaded again, it names the set portably
    again = yaml.safe_load(_download(client, "robot", opened.json()["robot"]).decode())
    assert again["catalogs"] == [portable]
    a = client.post("/api/fk", json={"robot": robot, "q": q}).json()["tool"]
    b = client.post("/api/fk", json={"robot": old, "q": q}).json()["tool"]
    assert a.keys() == b.keys() and a
    for ee in a:
        assert np.allclose(a[ee]["matrix"], b[ee]["matrix"], atol=1e-9)
    # any other example-relative name is still refused, with the names it may use
    bad = client.post("/api/fk", json={"robot": {**robot, "catalogs": ["modules/x.json"]},
                                       "q": q})
    assert bad.status_code >= 400 and "acdm:improv" in bad.text
