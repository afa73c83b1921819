"""Issue 29 item 11: `acdm import` writes only what acdm reads back, and long chains
import and export in bounded time and size."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

import acdm
from acdm.documents.yamlsource import MAX_NODES
from acdm.errors import NotSupportedError
from acdm.io.robot_writer import write_robot_files
from acdm.io.urdf_import import UrdfImport, import_urdf
from acdm.io.xml_text import MAX_INDENT_LEVEL

LINK = ('<link name="l{i}"><inertial><origin xyz="0 0 0.05"/><mass value="1"/><inertia '
        'ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><visual>'
        '<geometry><box size="0.05 0.05 0.1"/></geometry></visual></link>')
JOINT = ('<joint name="j{i}" type="revolute"><parent link="l{i}"/><child link="l{j}"/>'
         '<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" '
         'effort="10" velocity="1"/></joint>')


def chain(n: int) -> str:
    """A URDF chain of ``n`` revolute joints (``n + 1`` links)."""
    return "\n".join(['<robot name="chain">', *(LINK.format(i=i) for i in range(n + 1)),
                      *(JOINT.format(i=i, j=i + 1) for i in range(n)), "</robot>"])


@pytest.fixture(scope="module")
def long_chain() -> tuple[UrdfImport, float]:
    """A 5,000-joint chain imported, and the CPU seconds the import took."""
    text = chain(5000)
    start = time.process_time()
    imported = import_urdf("chain.urdf", text=text)
    return imported, time.process_time() - start


def test_an_import_too_large_to_read_back_is_refused_unwritten(
        tmp_path: Path, long_chain: tuple[UrdfImport, float]) -> None:
    imported = long_chain[0]
    start = time.process_time()
    with pytest.raises(NotSupportedError, match=f"more than the {MAX_NODES}") as info:
        write_robot_files(imported.description, imported.catalog.types, tmp_path / "out")
    assert time.process_time() - start < 5.0  # counted before any text is made
    assert "5001 modules" in str(info.value)
    assert list((tmp_path / "out").glob("*.yaml")) == []


def test_what_import_writes_is_read_back(tmp_path: Path) -> None:
    imported = import_urdf("chain.urdf", text=chain(300))
    files = write_robot_files(imported.description, imported.catalog.types, tmp_path)
    robot = acdm.load(files.robot)
    assert robot.dof == 300


def test_a_5000_link_chain_imports_and_exports_mjcf_in_bounded_time(
        long_chain: tuple[UrdfImport, float]) -> None:
    imported, cpu = long_chain
    start = time.process_time()
    robot = acdm.Robot(imported.description)
    mjcf = robot.to_mjcf()
    cpu += time.process_time() - start
    assert robot.dof == 5000 and mjcf.count("<body ") >= 5000
    assert cpu < 15.0, f"{cpu:.1f} CPU s"  # about 4 s on an idle machine
    deepest = max(len(line) - len(line.lstrip(" ")) for line in mjcf.splitlines())
    assert deepest == 2 * MAX_INDENT_LEVEL
    assert len(mjcf) < 1000 * 5000  # linear in the chain (it was 100 MB of spaces)
