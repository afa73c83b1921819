"""HEBI's A-2085-06 arm written as acdm writes it (examples/hebi): a kinematics-only
catalog of HEBI X-series parts and one expression with a line per module. Its forward
kinematics equals pinocchio's and acdm's URDF reader's on the URDF built from the same
published numbers (tests/data/hebi/A-2085-06.urdf, written by tools/make_hebi_urdf.py),
and the robot file is more than ten times shorter than that URDF (the counts the docs
state)."""

from __future__ import annotations

import importlib.util
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import acdm

pin = pytest.importorskip("pinocchio")

ROOT = Path(__file__).resolve().parents[2]
ROBOT = ROOT / "examples" / "hebi" / "a-2085-06.yaml"
CATALOG = ROOT / "examples" / "hebi" / "hebi-x-series.yaml"
URDF = ROOT / "tests" / "data" / "hebi" / "A-2085-06.urdf"
TOOL_LINK = "end_effector/INPUT_INTERFACE"


def _lines(path: Path) -> int:
    return len(path.read_text("utf-8").splitlines())


def _pinocchio_tool(Q: np.ndarray) -> np.ndarray:
    model = pin.buildModelFromXML(URDF.read_text("utf-8"))
    data = model.createData()
    assert [model.names[i] for i in range(1, model.njoints)] == [
        "J1_base", "J2_shoulder", "J3_elbow", "J4_wrist1", "J5_wrist2", "J6_wrist3"]
    frame = model.getFrameId(TOOL_LINK)
    out = np.empty((len(Q), 4, 4))
    for k, q in enumerate(Q):  # continuous joints: (cos q, sin q) each
        pin.framesForwardKinematics(model, data, np.ravel(np.column_stack(
            [np.cos(q), np.sin(q)])))
        out[k] = data.oMf[frame].homogeneous
    return out


def test_the_robot_is_kinematics_only() -> None:
    robot = acdm.load(ROBOT)
    assert robot.dof == 6
    cat = acdm.load_catalog(CATALOG)
    for name in ("X8-9", "X8-16", "X5-1", "X5HeavyRightOutside", "X5LightRight",
                 "X5Tube325-pi"):
        assert not cat[name].mass_known  # nothing but kind and geometry was given


def test_fk_equals_pinocchio_and_the_urdf_reader_on_the_published_urdf() -> None:
    robot = acdm.load(ROBOT)
    Q = np.random.default_rng(2085).uniform(-np.pi, np.pi, (200, 6))
    Q[0] = 0.0
    ours = robot.fkine(Q)
    reference = _pinocchio_tool(Q)
    scale = max(1.0, float(np.linalg.norm(reference[:, :3, 3], axis=-1).max()))  # m
    assert np.abs(ours - reference).max() <= 1e-12 * scale
    # stretched out, the tool is 0.1 + 2 x 0.325 m from J1's axis: the numbers are in
    assert np.linalg.norm(reference[0, :3, 3]) > 0.6
    # every joint axis, where it is and which way it turns: the Jacobians (base frame)
    model = pin.buildModelFromXML(URDF.read_text("utf-8"))
    data = model.createData()
    frame = model.getFrameId(TOOL_LINK)
    for q in Q[:20]:
        qp = np.ravel(np.column_stack([np.cos(q), np.sin(q)]))
        J = pin.computeFrameJacobian(model, data, qp, frame, pin.LOCAL_WORLD_ALIGNED)
        # pinocchio's continuous joints: one velocity per joint, as acdm's
        assert np.abs(robot.jacob0(q) - J).max() <= 1e-12 * scale
    imported = acdm.import_urdf(URDF).robot
    assert imported.dof == 6
    assert np.abs(imported.fkine(Q) - reference).max() <= 1e-12 * scale


def test_the_urdf_is_what_the_script_writes() -> None:
    spec = importlib.util.spec_from_file_location("make_hebi_urdf",
                                                  ROOT / "tools" / "make_hebi_urdf.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    tree = ET.ElementTree(module.build())
    ET.indent(tree, "  ")
    written = ET.fromstring(URDF.read_text("utf-8"))
    assert ET.tostring(written, encoding="unicode") == ET.tostring(tree.getroot(),
                                                                   encoding="unicode")


def test_the_robot_file_is_ten_times_shorter_as_the_docs_say() -> None:
    robot, catalog, urdf = _lines(ROBOT), _lines(CATALOG), _lines(URDF)
    assert 10 * robot <= urdf
    docs = (ROOT / "docs" / "module-sets.md").read_text("utf-8")
    m = re.search(r"robot file has\s+(\d+) lines.*?catalog\s+(\d+).*?URDF\s+(\d+) lines",
                  docs, re.S)
    assert m is not None, "docs/module-sets.md states the line counts"
    assert (int(m.group(1)), int(m.group(2)), int(m.group(3))) == (robot, catalog, urdf)
