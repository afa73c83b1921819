"""Resolving a URDF's mesh file names (package://, file://, paths)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from acdm.io.ros_packages import MeshFinder, package_roots

DATA = Path(__file__).resolve().parents[2] / "examples" / "ros"
PKG = DATA / "tiny_arm_description"
URDF = PKG / "urdf" / "tiny_arm.urdf"


def test_package_uris_resolve_from_package_paths_then_ros_package_path() -> None:
    finder = MeshFinder(URDF, package_roots([DATA], environ={}))
    path, why = finder.find("package://tiny_arm_description/meshes/base.stl")
    assert path == str(PKG / "meshes" / "base.stl") and why == ""
    env = {"ROS_PACKAGE_PATH": os.pathsep.join(["/nonexistent", str(DATA)])}
    assert package_roots(environ=env)[-1] == DATA
    path, _ = MeshFinder(URDF, package_roots(environ=env)).find(
        "package://tiny_arm_description/meshes/link_1.stl")
    assert path == str(PKG / "meshes" / "link_1.stl")


def test_a_package_is_found_by_its_package_xml_name(tmp_path: Path) -> None:
    folder = tmp_path / "src" / "some_folder"
    (folder / "meshes").mkdir(parents=True)
    (folder / "package.xml").write_text("<package><name>real_name</name></package>")
    (folder / "meshes" / "m.stl").write_bytes((PKG / "meshes" / "base.stl").read_bytes())
    finder = MeshFinder(None, package_roots([tmp_path], environ={}))
    assert finder.find("package://real_name/meshes/m.stl")[0] == str(folder / "meshes" / "m.stl")
    assert finder.find("package://some_folder/meshes/m.stl")[0] is not None  # as pinocchio


@pytest.mark.parametrize(("name", "reason"), [
    ("package://nowhere/meshes/a.stl", "package 'nowhere' was not found"),
    ("package://tiny_arm_description/../../../../etc/passwd", "leads out of package"),
    ("package://tiny_arm_description/meshes/none.stl", "does not exist"),
    ("package://tiny_arm_description", "names no package and file"),
    ("https://example.org/a.stl", "URLs are not fetched"),
    ("file:///etc/hostname", "outside the URDF's folder"),
    ("/etc/hostname", "outside the URDF's folder"),
    ("../../../../../../etc/hostname", "outside the URDF's folder"),
])
def test_what_cannot_be_resolved_says_why(name: str, reason: str) -> None:
    path, why = MeshFinder(URDF, package_roots([DATA], environ={})).find(name)
    assert path is None and reason in why


def test_relative_and_file_paths_inside_the_urdfs_package_resolve() -> None:
    finder = MeshFinder(URDF, package_roots(environ={}))
    assert finder.find("../meshes/link_3.stl")[0] == str(PKG / "meshes" / "link_3.stl")
    uri = (PKG / "meshes" / "link_2.stl").as_uri()
    assert finder.find(uri)[0] == str(PKG / "meshes" / "link_2.stl")
    assert "needs the URDF's own folder" in MeshFinder(None, ()).find("m.stl")[1]


def test_a_triple_slash_package_uri_is_read_as_pinocchio_reads_it() -> None:
    finder = MeshFinder(URDF, package_roots([DATA], environ={}))
    assert finder.find("package:///tiny_arm_description/meshes/base.stl")[0] is not None
