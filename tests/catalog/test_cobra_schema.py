"""The CoBRA database schema (acdm.catalog.cobra_schema): poses are rigid transforms,
numbers are bounded; every fault a located CatalogError, on modified copies of IMPROV."""

from __future__ import annotations

import json
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from acdm.catalog import Catalog, load_catalog
from acdm.catalog.cobra_schema import RIGID_TOLERANCE, ConnectorSpec
from acdm.errors import CatalogError
from tests.sets import IMPROV_DIR

ROOT = Path(__file__).resolve().parents[2]
IMPROV = IMPROV_DIR
Mutation = Callable[[dict[str, Any]], None]


@pytest.fixture(scope="module")
def improv_copy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the IMPROV folder (meshes included); each test writes its own file."""
    folder = tmp_path_factory.mktemp("improv") / "improv"
    shutil.copytree(IMPROV, folder)
    return folder


def variant(folder: Path, name: str, change: Mutation) -> Path:
    data = json.loads((IMPROV / "modules.json").read_text())
    change(data)
    path = folder / f"{name}.json"
    path.write_text(json.dumps(data, indent=1))
    return path


def refused(path: Path) -> CatalogError:
    with pytest.raises(CatalogError) as info:
        load_catalog(path, base=Catalog())
    err = info.value
    assert err.path == str(path) and err.line is not None
    return err


def _connector(data: dict[str, Any]) -> dict[str, Any]:
    """Module 3's (L7's) second connector, its distal one."""
    return data["modules"][3]["bodies"][0]["connectors"][1]  # type: ignore[no-any-return]


CONNECTOR = ("modules", 3, "bodies", 0, "connectors", 1, "pose")


def _rotation(data: dict[str, Any], change: Callable[[np.ndarray], np.ndarray]) -> None:
    c = _connector(data)
    T = np.array(c["pose"], dtype=float)
    T[:3, :3] = change(T[:3, :3])
    c["pose"] = T.tolist()


def _set(data: dict[str, Any], row: int, col: int, value: float) -> None:
    _connector(data)["pose"][row][col] = value


@pytest.mark.parametrize("change, words", [
    (lambda d: _rotation(d, lambda R: 1.5 * R), "a rotation scaled by 1.5"),
    (lambda d: _rotation(d, lambda R: R @ np.diag([-1.0, 1.0, 1.0])), "a mirror image"),
    (lambda d: _rotation(d, lambda R: R @ np.array([[1, 0.2, 0], [0, 1, 0], [0, 0, 1]])),
     "not orthonormal"),
    (lambda d: _set(d, 3, 2, 0.5), "the last row must be 0 0 0 1, got 0 0 0.5 1"),
    (lambda d: _set(d, 3, 3, 2.0), "the last row must be 0 0 0 1"),
    (lambda d: _set(d, 0, 0, _connector(d)["pose"][0][0] + 1e-6),
     "as if its entries were rounded"),
    (lambda d: _connector(d).pop("pose"), "a connector needs its pose"),
], ids=["scaled", "mirrored", "sheared", "last-row", "last-row-scale", "1e-6-off",
        "missing"])
def test_a_connector_pose_that_is_no_rigid_transform_is_refused(
        improv_copy: Path, change: Mutation, words: str) -> None:
    # Before: a ×1.5 or mirrored rotation became some rotation (a tool 0.595 m off
    # the one of the file), a missing pose the identity.
    err = refused(variant(improv_copy, "connector", change))
    assert err.key_path == CONNECTOR
    assert words in err.message


def test_a_pose_within_the_tolerance_is_read(improv_copy: Path) -> None:
    good = load_catalog(IMPROV / "modules.json", base=Catalog())
    nudged = load_catalog(variant(improv_copy, "nudged", lambda d: _set(
        d, 0, 0, _connector(d)["pose"][0][0] - RIGID_TOLERANCE / 10)), base=Catalog())
    ours, theirs = (np.array(c["L7"].surfaces[0][1].as_matrix(), dtype=float)
                    for c in (nudged, good))
    assert np.abs(ours - theirs).max() <= RIGID_TOLERANCE


@pytest.mark.parametrize("where, key_path", [
    (lambda d: d["modules"][7]["joints"][0]["poseChild"],
     ("modules", 7, "joints", 0, "poseChild")),
    (lambda d: d["modules"][7]["joints"][1]["poseParent"],
     ("modules", 7, "joints", 1, "poseParent")),
    (lambda d: d["modules"][3]["bodies"][0]["collision"][0]["pose"],
     ("modules", 3, "bodies", 0, "collision", 0, "pose")),
    (lambda d: d["modules"][2]["bodies"][0]["visual"][0]["pose"],
     ("modules", 2, "bodies", 0, "visual", 0, "pose")),
], ids=["poseChild", "poseParent", "collision", "visual"])
def test_every_pose_of_the_file_is_checked(improv_copy: Path, where: Callable[[Any], Any],
                                           key_path: tuple[object, ...]) -> None:
    def scale(data: dict[str, Any]) -> None:
        pose = where(data)
        for r in range(3):
            for c in range(3):
                pose[r][c] *= 1.5
    err = refused(variant(improv_copy, "pose", scale))
    # Before: a bad poseChild was reported at the collision geometry it moved.
    assert err.key_path == key_path and "a rotation scaled by 1.5" in err.message


def test_a_zeroed_rotation_entry_is_refused_before_any_nan(improv_copy: Path) -> None:
    # Issue #29: PB21's proximal connector pose[1][1] = 0.0 gave "ValueError: not a
    # finite number: nan" from deep inside the conversion.
    def zero(data: dict[str, Any]) -> None:
        pb21 = next(m for m in data["modules"] if m["header"]["name"] == "PB21")
        pb21["bodies"][0]["connectors"][0]["pose"][1][1] = 0.0
    err = refused(variant(improv_copy, "zeroed", zero))
    assert err.key_path == ("modules", 7, "bodies", 0, "connectors", 0, "pose")
    assert "not orthonormal" in err.message


@pytest.mark.parametrize("value", [int("9" * 309), -10**31, 10**31])
def test_a_huge_integer_is_refused_with_its_place(improv_copy: Path, value: int) -> None:
    # Issue #29: a 309-digit gearRatio was an OverflowError (an "internal error").
    def huge(data: dict[str, Any]) -> None:
        data["modules"][7]["joints"][0]["gearRatio"] = value
    err = refused(variant(improv_copy, "huge", huge))
    assert err.key_path == ("modules", 7, "joints", 0, "gearRatio")
    assert "too large" in err.message and "1e30" in err.message


def test_a_huge_translation_and_limit_are_refused(improv_copy: Path) -> None:
    def far(data: dict[str, Any]) -> None:
        _connector(data)["pose"][0][3] = 1e300
    assert refused(variant(improv_copy, "far", far)).key_path == CONNECTOR
    def limit(data: dict[str, Any]) -> None:
        data["modules"][7]["joints"][0]["limits"]["velocity"] = 10**400
    err = refused(variant(improv_copy, "limit", limit))
    assert err.key_path == ("modules", 7, "joints", 0, "limits", "velocity")


# -- the check itself, on random transforms --------------------------------------------

def _pose(R: np.ndarray, t: np.ndarray) -> list[list[float]]:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = R, t
    return T.tolist()  # type: ignore[no-any-return]


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.floats(0.2, 5.0))
def test_rotations_pass_and_their_scaled_or_mirrored_forms_fail(seed: int, s: float) -> None:
    rng = np.random.default_rng(seed)
    R = Rotation.random(random_state=rng).as_matrix()
    t = rng.uniform(-1, 1, 3)
    spec = ConnectorSpec.model_validate({"ID": "c", "pose": _pose(R, t)})
    np.testing.assert_array_equal(np.array(spec.pose), _pose(R, t))
    mirrored = R @ np.diag([1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="a mirror image"):
        ConnectorSpec.model_validate({"ID": "c", "pose": _pose(mirrored, t)})
    if abs(s - 1) > 1e-6:
        with pytest.raises(ValueError, match=f"a rotation scaled by {s:.6g}"):
            ConnectorSpec.model_validate({"ID": "c", "pose": _pose(s * R, t)})
