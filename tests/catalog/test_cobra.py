"""CoBRA / Timor module databases read as catalogs (acdm.catalog.cobra)."""

from __future__ import annotations

import builtins
import copy
import json
import os
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import acdm
from acdm.algebra.ast import Kind
from acdm.catalog import Catalog, load_catalog
from acdm.errors import CatalogError, ModuleDataWarning, RobotFileError
from tests.sets import IMPROV_DIR

ROOT = Path(__file__).resolve().parents[2]
IMPROV = ROOT / "src" / "acdm" / "catalog" / "sets" / "improv" / "modules.json"
PRIMITIVES = ROOT / "src" / "acdm" / "catalog" / "sets" / "geometric-primitives" / "modules.json"


def improv() -> Catalog:
    return load_catalog(IMPROV, base=Catalog())


def test_improv_database_is_read() -> None:
    cat = improv()
    assert len(cat) == 16
    kinds = {t.name: t.kind for t in cat}
    assert [n for n, k in kinds.items() if k is Kind.N] == ["PB21", "PB22", "PB23", "PB24"]
    assert all(k is Kind.L for n, k in kinds.items() if not n.startswith("PB"))
    pb = cat["PB21"]
    assert pb.dof == 2 and pb.joint is None and pb.length_unit == "m"
    assert [j.name for j in pb.joints] == ["21_joint_1", "21_joint_2"]
    j1, j2 = pb.joints
    # Two revolute axes that meet in one point (the PowerBall): z through the mount
    # centre, then the module's y axis at height 0.1013 m.
    assert [float(v) for v in j1.axis] == [0, 0, 1] and [float(v) for v in j1.point] == [0] * 3
    assert [float(v) for v in j2.axis] == [0, 1, 0]
    assert float(j2.point[2]) == pytest.approx(0.1013, abs=1e-12)
    assert (float(j1.upper), j1.peak_effort, j1.max_speed, j1.gear_ratio, j1.rated_effort) == (
        2.9671, 75.504, 1.2566, 160.0, None)
    assert (j1.friction_coulomb, j1.friction_viscous, j1.motor_inertia_kgm2,
            j1.max_acceleration) == (7.14, 15.68, 5.23e-05, 2.618)
    assert [(b.name, b.joint) for b in pb.bodies] == [
        ("21_body_1", 0), ("21_body_2", 1), ("21_body_3", 2)]
    assert pb.bodies[1].mass is not None and pb.bodies[1].mass.mass_kg == 3.9
    assert pb.mass.mass_kg == 3.9
    assert [(c.id, c.code, c.gender, c.type, c.size) for c in pb.connectors] == [
        ("21_proximal_connector", None, "f", "schunk", (1.0,)),
        ("21_distal_connector", 1, "m", "schunk", (1.0,))]
    assert pb.surface_codes == (1,) and pb.default_surface == 1
    assert any("not used" in n for n in pb.notes)
    base = cat["base"]
    assert base.kind is Kind.L and base.connectors[0].id == "base"  # the base connector
    assert base.mass.mass_kg == 0.0
    meshes = [s for t in cat for b in t.bodies for s in b.collision if s.kind == "mesh"]
    assert meshes and all(s.mesh is not None and s.mesh.endswith(".wrl") for s in meshes)


def test_improv_l5_has_a_non_physical_inertia_used_as_given() -> None:
    # The real database's L5: principal moments 0.000328, 0.000328, 0.000743 break the
    # triangle inequality. The module is used as given, with a warning; strict refuses.
    cat = load_catalog(IMPROV, base=Catalog())
    assert "modules.14.bodies.0.inertia" in cat["L5"].defect
    assert [t.name for t in cat if t.defect] == ["L5"]
    robot_file = {"name": "x", "catalogs": [str(IMPROV)], "expression": "L1 · L2",
                  "modules": {"L1": {"type": "base"}, "L2": {"type": "L5"}}}
    with pytest.warns(ModuleDataWarning, match="triangle inequality") as said:
        robot = acdm.load(robot_file)
    assert "modules.L2.type" in str(said[0].message) and "'L5'" in str(said[0].message)
    assert robot.description.instances[1].module_type == cat["L5"]
    with pytest.raises(RobotFileError) as info:
        acdm.load(robot_file, strict=True)
    assert "L5" in info.value.message and "triangle inequality" in info.value.message
    assert info.value.key_path == ("modules", "L2", "type")


def test_primitive_database_is_read() -> None:
    cat = load_catalog(PRIMITIVES, base=Catalog())
    assert cat.names == ("Prismatic Joint", "Revolute Joint", "Base", "Demo EEF",
                         "I shaped link 0.08-0.08-15", "I shaped link 0.08-0.08-30",
                         "I shaped link 0.08-0.08-45", "L shaped link 0.1-0.08-15",
                         "L shaped link 0.1-0.08-30", "L shaped link 0.1-0.08-45")
    rev, pri = cat["Revolute Joint"], cat["Prismatic Joint"]
    assert rev.kind is Kind.R and pri.kind is Kind.D
    # The revolute module turns about the module's x axis (its joint frame is the
    # proximal body's frame turned about y), half way along.
    assert [float(v) for v in rev.joint.axis] == [1, 0, 0]  # type: ignore[union-attr]
    assert [float(v) for v in rev.joint.point] == [0, 0, 0.15]  # type: ignore[union-attr]
    # Infinite limits in the file ("Infinity") mean unknown / unlimited.
    assert (pri.joint.peak_effort, pri.joint.max_speed) == (None, None)  # type: ignore[union-attr]
    assert (float(pri.joint.lower), float(pri.joint.upper)) == (0.0, 0.06)  # type: ignore[union-attr]
    link = cat["L shaped link 0.1-0.08-15"]
    assert [s.kind for s in link.bodies[0].collision] == ["cylinder", "cylinder", "sphere"]


# -- bad databases: each an acdm.errors error with the JSON key path -----------------

@pytest.fixture
def primitives(tmp_path: Path) -> tuple[Path, dict[str, Any]]:
    folder = tmp_path / "db"
    folder.mkdir()
    text = PRIMITIVES.read_text()
    return folder, json.loads(text)


def write(folder: Path, data: dict[str, Any]) -> Path:
    path = folder / "modules.json"
    path.write_text(json.dumps(data, indent=2))
    return path


def module(data: dict[str, Any], name: str) -> dict[str, Any]:
    found: dict[str, Any] = next(m for m in data["modules"] if m["header"]["name"] == name)
    return found


def error_of(path: Path) -> CatalogError:
    with pytest.raises(CatalogError) as info:
        load_catalog(path, base=Catalog())
    assert info.value.path == str(path)
    return info.value


def error_of_strict(path: Path) -> CatalogError:
    with pytest.raises(CatalogError) as info:
        load_catalog(path, base=Catalog(), strict=True)
    return info.value


def test_unknown_joint_type(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    module(data, "Revolute Joint")["joints"][0]["type"] = "helical"
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 1, "joints", 0, "type")
    assert "revolute" in err.message and err.line is not None


def test_bad_gender(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    module(data, "Base")["bodies"][0]["connectors"][1]["gender"] = "x"
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 2, "bodies", 0, "connectors", 1, "gender")


def test_joint_naming_a_missing_body(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    module(data, "Prismatic Joint")["joints"][0]["child"] = "J1_nowhere"
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 0, "joints", 0, "child")
    assert "J1_nowhere" in err.message and "J1_distal" in err.message


def test_body_joined_to_nothing(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    rev = module(data, "Revolute Joint")
    rev["joints"] = []
    err = error_of(write(folder, data))
    assert err.key_path[:3] == ("modules", 1, "bodies") and "joined to no other" in err.message


def test_nan_and_infinity_where_not_allowed(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    path = write(folder, data)
    text = path.read_text()
    path.write_text(text.replace('"mass": 0.3377840421139745', '"mass": NaN', 1))
    err = error_of(path)
    assert "NaN" in err.message and err.key_path == ("modules", 0, "bodies", 0, "mass")
    path.write_text(text.replace('"mass": 0.3377840421139745', '"mass": Infinity', 1))
    err = error_of(path)
    assert "Infinity" in err.message and err.key_path == ("modules", 0, "bodies", 0, "mass")


@pytest.mark.parametrize("inertia, words", [
    ([[1e-3, 0, 0], [0, 1e-3, 0], [0, 0, -1e-3]], "positive definite"),
    ([[1e-4, 0, 0], [0, 1e-4, 0], [0, 0, 5e-4]], "triangle inequality"),
])
def test_non_physical_inertia(primitives: tuple[Path, dict[str, Any]], inertia: list[Any],
                              words: str) -> None:
    folder, data = primitives
    module(data, "I shaped link 0.08-0.08-30")["bodies"][0]["inertia"] = inertia
    cat = load_catalog(write(folder, data), base=Catalog())
    defect = cat["I shaped link 0.08-0.08-30"].defect
    assert words in defect and "modules.5.bodies.0.inertia" in defect
    robot_file = {"name": "x", "catalogs": [str(folder / "modules.json")],
                  "expression": "L1 · L2",
                  "modules": {"L1": {"type": "Base"},
                              "L2": {"type": "I shaped link 0.08-0.08-30"}}}
    with pytest.warns(ModuleDataWarning, match=words):
        acdm.load(robot_file)
    with pytest.raises(RobotFileError, match=words):
        acdm.load(robot_file, strict=True)
    err = error_of_strict(folder / "modules.json")
    assert words in err.message and err.key_path == ("modules", 5, "bodies", 0, "inertia")


def test_massless_body_with_inertia(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    module(data, "Base")["bodies"][0]["inertia"] = [[1e-3, 0, 0], [0, 1e-3, 0], [0, 0, 1e-3]]
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 2, "bodies", 0, "inertia") and "massless" in err.message


def test_duplicate_ids(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, original = primitives
    data = copy.deepcopy(original)
    data["modules"][3]["header"]["ID"] = data["modules"][2]["header"]["ID"]
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 3, "header", "ID") and "two modules" in err.message
    data = copy.deepcopy(original)
    rev = module(data, "Revolute Joint")
    rev["bodies"][1]["ID"] = rev["bodies"][0]["ID"]
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 1, "bodies", 1, "ID")


def test_ambiguous_name_lists_the_ids(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    data["modules"][5]["header"]["name"] = data["modules"][4]["header"]["name"]
    err = error_of(write(folder, data))
    assert "ambiguous" in err.message and "i_15" in err.message and "i_30" in err.message


def _with_mesh(data: dict[str, Any], file: str) -> None:
    module(data, "Base")["bodies"][0]["visual"] = [
        {"type": "mesh", "parameters": {"file": file, "scale": 1.0}}]


def test_mesh_missing(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    _with_mesh(data, "meshes/base.stl")
    err = error_of(write(folder, data))
    assert err.key_path == ("modules", 2, "bodies", 0, "visual", 0, "parameters", "file")
    assert "does not exist" in err.message


@pytest.mark.parametrize("name", ["../outside.stl", "/etc/passwd.stl", "package://x/y.stl",
                                  "link/outside.stl"])
def test_mesh_outside_the_folder_is_never_read(primitives: tuple[Path, dict[str, Any]],
                                               name: str, monkeypatch: pytest.MonkeyPatch
                                               ) -> None:
    folder, data = primitives
    outside = folder.parent / "outside.stl"
    shutil.copy(IMPROV_DIR / "STLfiles" / "L1.stl", outside)
    (folder / "link").symlink_to(folder.parent)  # a link inside that leads out
    _with_mesh(data, name)
    path = write(folder, data)
    opened: list[str] = []
    real_open = builtins.open

    def watch(file: Any, *args: Any, **kwargs: Any) -> Any:
        opened.append(os.path.realpath(file) if isinstance(file, str | os.PathLike)
                      else str(file))
        return real_open(file, *args, **kwargs)

    real_os_open = os.open

    def watch_os(file: Any, *args: Any, **kwargs: Any) -> Any:
        opened.append(os.path.realpath(file))
        return real_os_open(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", watch)
    monkeypatch.setattr(os, "open", watch_os)  # how acdm.documents.files opens
    err = error_of(path)
    assert err.key_path == ("modules", 2, "bodies", 0, "visual", 0, "parameters", "file")
    assert "outside" in err.message or "relative" in err.message
    inside = os.path.realpath(folder)
    assert opened and all(p.startswith(inside + os.sep) for p in opened), opened


def test_a_good_mesh_inside_the_folder(primitives: tuple[Path, dict[str, Any]]) -> None:
    folder, data = primitives
    (folder / "meshes").mkdir()
    shutil.copy(IMPROV_DIR / "STLfiles" / "L1.stl",
                folder / "meshes" / "base.stl")
    _with_mesh(data, "meshes/base.stl")
    cat = load_catalog(write(folder, data), base=Catalog())
    shape = cat["Base"].bodies[0].visual[0]
    assert shape.kind == "mesh" and shape.mesh == str((folder / "meshes" / "base.stl").resolve())


def test_cobra_catalog_merges_over_the_builtin_and_robot_files_name_it() -> None:
    cat = load_catalog(IMPROV)
    robot = acdm.load({"name": "x", "catalogs": [str(IMPROV)], "expression": "L1 · N2",
                       "modules": {"L1": {"type": "base"}, "N2": {"type": "PB21"}}})
    assert "Type1" in cat and "PB21" in cat
    assert robot.dof == 2 and robot.joint_names == ("N2.1", "N2.2")
    np.testing.assert_allclose(robot.qlim, [[-2.9671] * 2, [2.9671] * 2])
