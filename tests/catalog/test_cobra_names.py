"""Module names with spaces (every geometric-primitive module has them) wherever a
robot file, an inventory or a lookup names a type; names a file could not write are
refused where the database gives them."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

import acdm
from acdm.catalog import Catalog, load_catalog
from acdm.errors import CatalogError, RobotFileError
from tests.sets import PRIMITIVES

ROOT = Path(__file__).resolve().parents[2]


def test_every_spaced_name_binds_in_a_yaml_robot_file(tmp_path: Path) -> None:
    cat = load_catalog(PRIMITIVES, base=Catalog())
    spaced = [n for n in cat.names if " " in n]
    assert len(spaced) == 9  # all but "Base"
    links = [n for n in spaced if cat[n].kind.value == "L" and n != "Demo EEF"]
    # Plain (unquoted) YAML scalars with spaces, dots and dashes.
    lines = ["name: spaced", f"catalogs: [{PRIMITIVES}]",
             "expression: " + " · ".join(
                 ["L1", "R2", "D3", *(f"L{k}" for k in range(4, 4 + len(links))),
                  f"L{4 + len(links)}"]),
             "modules:", "  L1: {type: Base}", "  R2: {type: Revolute Joint}",
             "  D3: {type: Prismatic Joint}",
             *(f"  L{k}: {{type: {n}}}" for k, n in enumerate(links, start=4)),
             f"  L{4 + len(links)}: {{type: Demo EEF}}"]
    path = tmp_path / "spaced.yaml"
    path.write_text("\n".join(lines) + "\n")
    robot = acdm.load(path, allow_paths=[PRIMITIVES.parent])
    bound = [i.module_type.name for i in robot.instances if i.module_type is not None]
    assert bound == ["Base", "Revolute Joint", "Prismatic Joint", *links, "Demo EEF"]
    assert robot.dof == 2


def test_a_misspelt_spaced_name_is_an_error_that_suggests_it() -> None:
    with pytest.raises(RobotFileError) as info:
        acdm.load({"name": "x", "catalogs": [str(PRIMITIVES)], "expression": "L1 · R2",
                   "modules": {"L1": {"type": "Base"}, "R2": {"type": "Revolute  Joint"}}})
    err = info.value
    assert err.key_path == ("modules", "R2", "type")
    assert "did you mean 'Revolute Joint'?" in err.message
    # Names with spaces are quoted in the list of valid ones, so they read as one name.
    assert "'I shaped link 0.08-0.08-15', 'I shaped link 0.08-0.08-30'" in err.message


def test_lookups_take_the_name_as_written() -> None:
    cat = load_catalog(PRIMITIVES)
    assert cat["L shaped link 0.1-0.08-45"].name == "L shaped link 0.1-0.08-45"
    assert "Revolute Joint" in cat and "Revolute joint" not in cat
    with pytest.raises(CatalogError, match="did you mean 'Demo EEF'"):
        cat["Demo eef"]


@pytest.mark.parametrize("name", [" Base", "Base ", "Ba\tse", "Base\n", "Ba\u0000se"])
def test_a_name_no_file_could_write_is_refused(tmp_path: Path, name: str) -> None:
    folder = tmp_path / "db"
    shutil.copytree(PRIMITIVES.parent, folder)
    data = json.loads(PRIMITIVES.read_text())
    data["modules"][2]["header"]["name"] = name
    (folder / "modules.json").write_text(json.dumps(data))
    with pytest.raises(CatalogError) as info:
        load_catalog(folder / "modules.json", base=Catalog())
    assert info.value.key_path == ("modules", 2, "header", "name")
    assert "may not begin or end with spaces" in info.value.message
