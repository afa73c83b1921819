"""Portable names of the module sets that ship with acdm (``catalogs: [acdm:improv]``):
resolved from the installed package, wherever the robot file is; unknown names refused
with the valid ones and the key path and line; the package data is where they resolve
and is in the wheel's package-data globs; the robot cache sees a shipped set's bytes."""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog import portable
from acdm.catalog.portable import SETS, is_portable, portable_name, shipped_set, shipped_sets
from acdm.errors import FileError, RobotFileError
from acdm.io import robot_cache
from acdm.robots.serial import Robot

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = Path(acdm.__file__).resolve().parent

ROBOT = """name: portable
units: {length: mm}
catalogs: [acdm:improv]
expression: "L1 · N2 · L3"
modules:
  L1: {type: base}
  N2: {type: PB21}
  L3: {type: L3}
"""


def test_every_set_resolves_inside_the_installed_package() -> None:
    sets = shipped_sets()
    assert set(sets) == {"acdm:improv", "acdm:geometric-primitives"}
    for name, file in sets.items():
        assert file.is_file() and file.name == "modules.json"
        assert file.resolve().is_relative_to(PACKAGE / "catalog" / "sets")
        assert portable_name(file) == name and shipped_set(name) == file
        assert '"modules"' in file.read_text(encoding="utf-8")
    assert (PACKAGE / "catalog" / "sets" / "LICENSE-timor").is_file()
    # the IMPROV meshes lie beside its database, where the catalog reader looks
    assert len(list((sets["acdm:improv"].parent / "STLfiles").rglob("*.stl"))) == 6


def test_package_data_globs_cover_every_shipped_file() -> None:
    # what setuptools puts in the wheel: the files matching pyproject's package-data
    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())[
        "tool"]["setuptools"]["package-data"]["acdm"]
    src = ROOT / "src" / "acdm"
    covered = {p for g in globs for p in src.glob(g) if p.is_file()}
    shipped = {p for p in (src / "catalog" / "sets").rglob("*") if p.is_file()}
    assert len(shipped) >= 15 and shipped <= covered


def test_examples_modules_is_the_package_folder() -> None:
    # the source checkout keeps examples/modules/ as a link to the packaged sets, for
    # users (the files are in git once; no test or tool goes through it:
    # tests/test_set_paths.py); a checkout without links (Windows by default) has the
    # link's target as the text of a plain file
    link = ROOT / "examples" / "modules"
    if link.is_symlink():
        assert link.resolve() == (ROOT / "src" / "acdm" / "catalog" / "sets").resolve()
    else:
        assert link.is_file()
        assert link.read_text(encoding="utf-8").strip() == "../src/acdm/catalog/sets"


def test_a_robot_file_alone_opens_with_a_portable_name(tmp_path: Path) -> None:
    alone = tmp_path / "alone.yaml"
    alone.write_text(ROBOT, encoding="utf-8")
    beside = tmp_path / "beside"
    shutil.copytree(shipped_sets()["acdm:improv"].parent, beside / "improv")
    by_path = beside / "robot.yaml"
    by_path.write_text(ROBOT.replace("acdm:improv", "improv/modules.json"), encoding="utf-8")
    a, b = acdm.load(alone), acdm.load(by_path)
    assert isinstance(a, Robot) and isinstance(b, Robot)
    assert a.dof == b.dof == 2
    q = np.array([0.3, -0.7])
    assert np.allclose(a.fkine(q), b.fkine(q), atol=1e-12)
    # its meshes come from the package
    meshes = {s.mesh for i in a.instances if i.module_type is not None
              for body in i.module_type.bodies for s in body.visual if s.mesh}
    assert meshes and all(Path(m).resolve().is_relative_to(PACKAGE) for m in meshes)


@pytest.mark.parametrize("name", ["acdm:IMPROV", '"acdm:"', "acdm:improv/modules.json"])
def test_an_unknown_portable_name_is_refused_with_the_valid_ones(tmp_path: Path,
                                                                 name: str) -> None:
    file = tmp_path / "robot.yaml"
    file.write_text(ROBOT.replace("[acdm:improv]", f"\n  - base.yaml\n  - {name}"),
                    encoding="utf-8")
    (tmp_path / "base.yaml").write_text("modules: {}\n", encoding="utf-8")
    with pytest.raises(RobotFileError) as caught:
        acdm.load(file)
    err = caught.value
    assert err.key_path == ("catalogs", 1) and err.line == 5 and err.column == 5
    assert "acdm:geometric-primitives, acdm:improv" in err.message
    assert str(file) in str(err)


def test_a_file_whose_name_starts_with_the_prefix_is_written_dot_slash(tmp_path: Path
                                                                         ) -> None:
    assert not is_portable("./acdm:mine.yaml") and is_portable("acdm:mine.yaml")
    (tmp_path / "acdm:mine.yaml").write_text(
        "modules:\n  Tiny: {kind: L, envelope: [40, 40, 50], layout: box, mass: 0.2}\n",
        encoding="utf-8")
    file = tmp_path / "robot.yaml"
    file.write_text("name: t\ncatalogs: [./acdm:mine.yaml]\nexpression: L1\n"
                    "modules:\n  L1: {type: Tiny}\n", encoding="utf-8")
    robot = acdm.load(file)
    assert isinstance(robot, Robot) and robot.dof == 0


def test_an_inventory_names_a_set_portably(tmp_path: Path) -> None:
    from acdm.design.inventory import load_inventory

    text = (ROOT / "examples" / "design-improv-inventory.yaml").read_text(encoding="utf-8")
    assert "catalogs: [acdm:improv]" in text
    (tmp_path / "inv.yaml").write_text(text, encoding="utf-8")  # alone in a folder
    inventory = load_inventory(tmp_path / "inv.yaml")
    assert [c.path for c in inventory.catalogs] == [str(shipped_sets()["acdm:improv"])]
    (tmp_path / "bad.yaml").write_text(text.replace("acdm:improv", "acdm:nope"),
                                       encoding="utf-8")
    with pytest.raises(FileError, match="acdm:improv"):
        load_inventory(tmp_path / "bad.yaml")


def test_the_robot_cache_checks_a_shipped_sets_bytes(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    # the package's sets copied to a folder of the test, so that one can change
    sets = tmp_path / "sets"
    shutil.copytree(portable.sets_folder(), sets)
    monkeypatch.setattr(portable, "sets_folder", lambda: sets)
    monkeypatch.setenv("ACDM_CACHE_DIR", str(tmp_path / "cache"))
    file = tmp_path / "robot.yaml"
    file.write_text(ROBOT, encoding="utf-8")
    first = robot_cache.cached_description(file)
    again = robot_cache.cached_description(file)
    assert again == first  # from the entry
    database = sets / SETS["acdm:improv"] / "modules.json"
    text = database.read_text(encoding="utf-8")
    assert text.count('"mass": 1.4,') == 2  # the body of L3 and one other
    database.write_text(text.replace('"mass": 1.4,', '"mass": 2.4,'), encoding="utf-8")
    changed = robot_cache.cached_description(file)

    def mass(description: object) -> float:
        (l3,) = [i for i in description.instances if i.name == "L3"]  # type: ignore[attr-defined]
        return float(l3.module_type.mass.mass_kg)

    assert mass(first) == pytest.approx(1.4) and mass(changed) == pytest.approx(2.4)


def test_a_design_writes_a_shipped_set_by_its_portable_name(tmp_path: Path) -> None:
    from acdm.design.evaluate import Evaluation
    from acdm.design.report import write_robots

    best = Evaluation(key="L1_1 * N2_1 * L3_1 | L1=base N2=PB21 L3=L3", index=0,
                      expression="", types=("base", "PB21", "L3"), modules=3, dof=2,
                      mass=0.0, feasible=True, stage="ok", reason="")
    (written,) = write_robots([(0, best)], tmp_path / "best", 1, {
        "length_unit": "mm", "catalogs": [str(shipped_sets()["acdm:improv"])]}, ["modules"])
    assert "catalogs: ['acdm:improv']" in written.read_text(encoding="utf-8")
    robot = acdm.load(written)  # alone in its folder
    assert isinstance(robot, Robot) and robot.dof == 2


def test_a_link_to_the_shipped_sets_may_be_followed_and_no_other(tmp_path: Path) -> None:
    # as examples/modules in a source checkout: a link out of the robot file's folder
    folder = tmp_path / "robots"
    folder.mkdir()
    (folder / "modules").symlink_to(portable.sets_folder(), target_is_directory=True)
    file = folder / "robot.yaml"
    file.write_text(ROBOT.replace("acdm:improv", "modules/improv/modules.json"),
                    encoding="utf-8")
    linked = acdm.load(file)
    assert isinstance(linked, Robot) and linked.dof == 2
    # a link to any other catalog outside the folder is still refused
    outside = tmp_path / "outside"
    shutil.copytree(portable.sets_folder() / "improv", outside / "improv")
    (folder / "other").symlink_to(outside, target_is_directory=True)
    file.write_text(ROBOT.replace("acdm:improv", "other/improv/modules.json"),
                    encoding="utf-8")
    with pytest.raises(RobotFileError, match="outside the folder") as caught:
        acdm.load(file)
    assert caught.value.key_path == ("catalogs", 0) and caught.value.line == 3


def test_every_reader_takes_a_portable_name_and_refuses_a_missing_file(
        tmp_path: Path) -> None:
    """``acdm.load_catalog`` and ``load_module_set`` resolve ``acdm:NAME`` like robot
    files do (the one resolver, ``catalog_source``); a file that does not exist or an
    unknown name is a :class:`~acdm.errors.FileError` naming it and the valid sets,
    never a raw ``OSError`` or a reading of the name as YAML text."""
    from acdm.catalog.portable import catalog_source
    from acdm.catalog.types import Catalog
    from acdm.errors import CatalogError
    from acdm.tasks.assembly import KNOWN_SETS, load_module_set

    assert "L1" in acdm.load_catalog("acdm:improv", base=Catalog())
    assert load_module_set("acdm:improv").path == str(shipped_set("acdm:improv").resolve())
    assert catalog_source("acdm:improv") == shipped_set("acdm:improv")
    assert set(KNOWN_SETS.values()) == set(SETS.values())  # one table
    missing = str(tmp_path / "none.json")
    for call in (acdm.load_catalog, load_module_set):
        for bad, says in ((missing, "no such file"), ("acdm:nope", "not a module set")):
            with pytest.raises(CatalogError) as err:
                call(bad)
            assert says in str(err.value) and "acdm:improv" in str(err.value)
            assert not isinstance(err.value, OSError)


def test_a_zip_imported_install_extracts_the_sets_or_says_to_install_unzipped(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """From a zip archive the package's folder is no path on disk: the sets are
    extracted to a real folder (Python ≥ 3.12), or the error says acdm must be
    installed unzipped (3.11, whose ``as_file`` cannot extract a folder) — never a
    path that points nowhere."""
    import sys
    import types
    import zipfile
    from importlib import resources

    from acdm.errors import CatalogError

    archive = tmp_path / "acdm.zip"
    with zipfile.ZipFile(archive, "w") as z:
        for file in sorted((portable.sets_folder() / "improv").rglob("*")):
            if file.is_file():
                name = file.relative_to(portable.sets_folder()).as_posix()
                z.write(file, f"acdm/catalog/sets/{name}")
    root = zipfile.Path(archive, "acdm/catalog/")
    fake = types.SimpleNamespace(files=lambda _: root, as_file=resources.as_file)
    monkeypatch.setattr(portable, "resources", fake)
    monkeypatch.setattr(portable, "_extracted", None)
    if sys.version_info >= (3, 12):
        folder = portable.sets_folder()
        assert (folder / "improv" / "modules.json").is_file()
        assert shipped_set("acdm:improv") == folder / "improv" / "modules.json"
    else:
        with pytest.raises(CatalogError, match="installed as plain files, not imported"):
            shipped_set("acdm:improv")
