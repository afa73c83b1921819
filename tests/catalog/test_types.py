"""Module-type data classes (acdm.catalog.types)."""

from __future__ import annotations

import math
from dataclasses import replace
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from acdm.algebra.ast import Kind
from acdm.catalog import Catalog, Joint, MassProperties, ModuleType, Pose, builtin_catalog
from acdm.catalog.layout import box_layout
from acdm.errors import CatalogError
from acdm.exact import Real

angles = st.floats(-math.pi, math.pi, allow_nan=False)


def rot(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    out = np.eye(3)
    out[i, i], out[i, j], out[j, i], out[j, j] = c, -s, s, c
    return out


@given(angles, angles, angles)
def test_pose_rotation_is_rz_ry_rx(roll: float, pitch: float, yaw: float) -> None:
    pose = Pose((1, 2, 3), (Real.of(roll), Real.of(pitch), Real.of(yaw)))
    expected = rot(2, yaw) @ rot(1, pitch) @ rot(0, roll)
    matrix = pose.as_matrix()
    np.testing.assert_allclose(matrix[:3, :3], expected, atol=1e-12)
    assert matrix[:3, 3].tolist() == [1.0, 2.0, 3.0]
    assert matrix[3].tolist() == [0.0, 0.0, 0.0, 1.0]


def test_pose_is_exact_and_defaults_to_identity() -> None:
    pose = Pose((0, 0.1, Fraction(1, 3)), (0, Real(pi=Fraction(1, 2)), 0))
    assert pose.xyz == (Real(0), Real(Fraction(1, 10)), Real(Fraction(1, 3)))
    assert all(isinstance(v, Real) for v in (*pose.xyz, *pose.rpy))
    np.testing.assert_array_equal(Pose().as_matrix(), np.eye(4))
    with pytest.raises(CatalogError, match="3 values"):
        Pose((1, 2))  # type: ignore[arg-type]
    with pytest.raises(CatalogError, match="finite"):
        Pose((1, 2, math.inf))


def joint(**changes: object) -> Joint:
    args: dict[str, object] = dict(axis=(0, 0, 1), point=(0, 0, 0), lower=-1, upper=1,
                                   max_speed=1.0, rated_effort=10.0, peak_effort=20.0)
    args.update(changes)
    return Joint(**args)  # type: ignore[arg-type]


def test_joint_invariants() -> None:
    assert joint().lower == -1 and isinstance(joint().upper, Real)
    with pytest.raises(CatalogError, match="unit vector"):
        joint(axis=(0, 0, 2))
    with pytest.raises(CatalogError, match="lower limit"):
        joint(lower=2)
    with pytest.raises(CatalogError, match="max_speed"):
        joint(max_speed=0.0)
    with pytest.raises(CatalogError, match="peak effort"):
        joint(peak_effort=5.0)


def test_uniform_box_mass_properties() -> None:
    m = MassProperties.uniform_box(12.0, (100, 200, 300), "mm")
    assert m.com == (0.0, 0.0, 150.0)
    ixx, iyy, izz, *products = m.inertia_kgm2
    assert ixx == pytest.approx(1.0 * (0.2**2 + 0.3**2), rel=1e-12)
    assert iyy == pytest.approx(1.0 * (0.1**2 + 0.3**2), rel=1e-12)
    assert izz == pytest.approx(1.0 * (0.1**2 + 0.2**2), rel=1e-12)
    assert products == [0.0, 0.0, 0.0]
    assert MassProperties.uniform_box(12.0, (0.1, 0.2, 0.3), "m").inertia_kgm2[0] == \
        pytest.approx(ixx, rel=1e-12)
    with pytest.raises(CatalogError, match="mass"):
        MassProperties(-1.0, (0, 0, 0), (1, 1, 1, 0, 0, 0))
    # A massless body is valid (a CoBRA base plate); catalog files still need mass > 0
    # (their schema, tests/catalog/test_loader.py).
    assert MassProperties(0.0, (0, 0, 0), (0, 0, 0, 0, 0, 0)).mass_kg == 0.0


def module(**changes: object) -> ModuleType:
    args: dict[str, object] = dict(
        name="T", kind=Kind.R, length_unit="mm", envelope=(90.0, 90.0, 181.0), joint=joint(),
        surfaces=box_layout((90, 90, 181)), default_surface=1,
        mass=MassProperties.uniform_box(5.5, (90, 90, 181), "mm"))
    args.update(changes)
    return ModuleType(**args)  # type: ignore[arg-type]


def test_module_type_invariants() -> None:
    with pytest.raises(CatalogError, match="kind N has several joints"):
        module(kind=Kind.N)
    with pytest.raises(CatalogError, match="no joint"):
        module(kind=Kind.L)
    with pytest.raises(CatalogError, match="needs one"):
        module(joint=None)
    with pytest.raises(CatalogError, match="envelope"):
        module(envelope=(90.0, -1.0, 181.0))
    with pytest.raises(CatalogError, match="length unit"):
        module(length_unit="inch")
    with pytest.raises(CatalogError, match="default surface 9"):
        module(default_surface=9)
    with pytest.raises(CatalogError, match="distinct"):
        module(surfaces=((1, Pose()), (1, Pose())))


def test_surfaces_are_sorted_and_looked_up() -> None:
    t = module(surfaces=((3, Pose((0, 0, 3))), (1, Pose((0, 0, 1)))))
    assert t.surface_codes == (1, 3)
    assert t.surface() == t.surface(1) == Pose((0, 0, 1))
    with pytest.raises(CatalogError) as info:
        t.surface(7)
    assert "has no surface 7; valid codes: 1, 3" in info.value.message
    assert info.value.key_path == ("modules", "T", "surfaces")


def test_in_length_unit_converts_exactly() -> None:
    t = builtin_catalog()["Linear300"]
    m = t.in_length_unit("m")
    assert m.length_unit == "m" and m.envelope == pytest.approx((0.12, 0.12, 0.4))
    assert m.surface(1).xyz[2] == Real(Fraction(2, 5))
    assert m.joint is not None and t.joint is not None
    assert m.joint.upper == Fraction(3, 10) and m.joint.max_speed == pytest.approx(0.5)
    assert m.mass.com == pytest.approx((0, 0, 0.2)) and m.mass.inertia_kgm2 == t.mass.inertia_kgm2
    r = builtin_catalog()["Type1"].in_length_unit("cm")
    assert r.joint is not None and r.joint.upper == Real(pi=2)  # angles unchanged
    assert t.in_length_unit("mm") is t


def test_catalog_lookup() -> None:
    a, b = module(name="Alpha"), module(name="Beta")
    cat = Catalog((a, b))
    assert cat["Beta"] is b and "Alpha" in cat and "Gamma" not in cat and 3 not in cat
    assert cat.names == ("Alpha", "Beta") and list(cat) == [a, b] and len(cat) == 2
    with pytest.raises(CatalogError) as info:
        cat["Alpah"]
    assert "unknown module type 'Alpah'; did you mean 'Alpha'?" in info.value.message
    assert "valid names: Alpha, Beta" in info.value.message
    with pytest.raises(CatalogError, match="defined twice"):
        Catalog((a, a))


def test_merged_over_overrides_in_place_and_extends() -> None:
    base = builtin_catalog()
    mine = replace(base["Type2"], description="mine")
    new = module(name="Type9")
    merged = Catalog((new, mine)).merged_over(base)
    assert merged.names == (*base.names, "Type9")
    assert merged["Type2"].description == "mine" and merged["Type1"] is base["Type1"]
    assert base["Type2"].description != "mine"  # the base is not changed
