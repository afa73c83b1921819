"""User catalog files (acdm.catalog.loader and schema): rules, errors and locations."""

from __future__ import annotations

import json
import math
import warnings
from fractions import Fraction
from pathlib import Path

import pytest

from acdm.algebra.ast import Kind
from acdm.catalog import Catalog, builtin_catalog, load_catalog
from acdm.errors import AcdmWarning, CatalogError
from acdm.exact import Real

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "catalog-user.yaml"

BASE = """\
units: {length: mm}
modules:
  Type4:
    kind: R
    envelope: [180, 180, 360]
    layout: box
    surfaces:
      6: {xyz: [0, 0, 180], rpy: [0, pi/2, 0]}
    default_surface: 1
    joint:
      axis: [0, 0, 1]
      point: [0, 0, 0]
      range: [-pi, pi]
      max_speed: 30 rpm
      rated_torque: 900
      peak_torque: 2000
    mass: 18.0
"""


def load(text: str) -> Catalog:
    return load_catalog(text, name="cat.yaml", base=Catalog())


def error(text: str) -> CatalogError:
    with pytest.raises(CatalogError) as info:
        load(text)
    return info.value


def edit(old: str, new: str) -> str:
    assert old in BASE
    return BASE.replace(old, new, 1)


def test_base_text_loads() -> None:
    t = load(BASE)["Type4"]
    assert t.kind is Kind.R and t.surface_codes == (1, 2, 3, 4, 5, 6)
    assert t.surface(6).rpy == (0, Real(pi=Fraction(1, 2)), 0)
    assert t.surface(2).xyz == (90, 0, 270)
    assert t.joint is not None and t.joint.max_speed == math.pi
    assert (t.joint.lower, t.joint.upper) == (Real(pi=-1), Real(pi=1))
    assert t.source == "user catalog cat.yaml"


def test_example_user_catalog() -> None:
    cat = load_catalog(EXAMPLE)
    assert cat.names[:len(builtin_catalog())] == builtin_catalog().names
    larger, smaller = cat["Type4"], cat["Type0"]
    one, three = builtin_catalog()["Type1"], builtin_catalog()["Type3"]
    assert larger.envelope > one.envelope and larger.mass.mass_kg > one.mass.mass_kg
    assert smaller.envelope < three.envelope and smaller.mass.mass_kg < three.mass.mass_kg
    assert larger.joint is not None and smaller.joint is not None
    assert larger.joint.rated_effort > one.joint.rated_effort  # type: ignore[union-attr]
    assert smaller.surface_codes == (1, 2)
    assert smaller.joint.upper == Real(pi=Fraction(17, 18))  # 170 deg, exact
    assert smaller.mass.com == (0.0, 0.0, 65.0)
    assert smaller.mass.inertia_kgm2 == (0.006, 0.006, 0.0025, 0.0, 0.0, 0.0)


@pytest.mark.parametrize(("old", "new", "key_path", "line", "fragment"), [
    ("    mass: 18.0\n", "    mass: 18.0\n    mass: 19.0\n", "modules.Type4.mass", 18,
     "duplicate key 'mass' (first at line 17, again at line 18)"),
    ("mass: 18.0", "mass: .inf", "modules.Type4.mass", 17, "non-finite"),
    ("rated_torque: 900", "rated_torque: .nan", "modules.Type4.joint.rated_torque", 15,
     "non-finite"),
    ("[180, 180, 360]", "[180, 0, 360]", "modules.Type4.envelope", 5,
     "item 2 of [x, y, z]: must be a positive length, got 0"),
    ("[180, 180, 360]", "[180, 180, -1]", "modules.Type4.envelope", 5, "positive length"),
    ("[180, 180, 360]", "[180, 180]", "modules.Type4.envelope", 5, "list of 3 values"),
    ("range: [-pi, pi]", "range: [pi, -pi]", "modules.Type4.joint.range", 13,
     "lower limit pi is above upper limit -pi"),
    ("axis: [0, 0, 1]", "axis: [0, 0, 0]", "modules.Type4.joint.axis", 11, "no direction"),
    ("axis: [0, 0, 1]", "axis: [0, pi, 1]", "modules.Type4.joint.axis", 11, "no pi"),
    ("rpy: [0, pi/2, 0]", "rpy: [0, cos(1), 0]", "modules.Type4.surfaces.6.rpy", 8,
     "unknown name 'cos'"),
    ("rpy: [0, pi/2, 0]", "rpy: [0, __import__('os'), 0]", "modules.Type4.surfaces.6.rpy", 8,
     "unknown name '__import__'"),
    ("rpy: [0, pi/2, 0]", "rpy: [0, 2**3, 0]", "modules.Type4.surfaces.6.rpy", 8, "power"),
    ("mass: 18.0", "mass: '18.0'", "modules.Type4.mass", 17, "got the string '18.0'"),
    ("mass: 18.0", "mass: 18 kg", "modules.Type4.mass", 17, "got the string '18 kg'"),
    ("mass: 18.0", "mass: true", "modules.Type4.mass", 17, "true/false"),
    ("mass: 18.0", "mass: 0", "modules.Type4.mass", 17, "positive"),
    ("kind: R", "kind: N", "modules.Type4.kind", 4, "kind must be one of 'R', 'D', 'L'"),
    ("    kind: R\n", "", "modules.Type4", 3, "'kind' is missing"),
    ("    mass: 18.0\n", "    mas: 18.0\n", "modules.Type4.mas", 17,
     "unknown key 'mas'; did you mean 'mass'?"),
    # the mass may be left out (kinematics only, tests/catalog/test_kinematics_only.py);
    # the geometry may not
    ("    envelope: [180, 180, 360]\n", "", "modules.Type4.envelope", 3,
     "required key is missing"),
    ("max_speed: 30 rpm", "max_speed: 30 m/s", "modules.Type4.joint.max_speed", 14,
     "linear speed"),
    ("max_speed: 30 rpm", "max_speed: 0 rpm", "modules.Type4.joint.max_speed", 14,
     "positive"),
    ("peak_torque: 2000", "peak_torque: 800", "modules.Type4.joint.peak_torque", 16,
     "below rated_torque"),
    ("rated_torque: 900", "rated_force: 900", "modules.Type4.joint.rated_force", 15,
     "unknown key 'rated_force'"),
    ("default_surface: 1", "default_surface: 9", "modules.Type4.default_surface", 9,
     "not one of the surface codes 1, 2, 3, 4, 5, 6"),
    ("layout: box", "layout: round", "modules.Type4.layout", 6, "'box'"),
    ("{length: mm}", "{length: inch}", "units.length", 1, "'mm', 'cm' or 'm'"),
    ("  Type4:", "  4Type:", "modules.4Type", 3, "a name must start with a letter"),
    ("6: {xyz", "-6: {xyz", "modules.Type4.surfaces.-6", 8, "surface code"),
    ("xyz: [0, 0, 180]", "xyz: [0, 0, 180], quat: [1, 0, 0, 0]",
     "modules.Type4.surfaces.6.quat", 8, "unknown key 'quat'"),
    ("mass: 18.0", "mass: 18.0\n    inertia: [1, 1, 3, 0, 0, 0]", "modules.Type4.inertia", 18,
     "triangle inequality"),
    ("mass: 18.0", "mass: 18.0\n    inertia: [1, 1, 1, 2, 0, 0]", "modules.Type4.inertia", 18,
     "positive definite"),
    ("mass: 18.0", "mass: 18.0\n    repeatability: -1 deg", "modules.Type4.repeatability", 18,
     "≥ 0"),
    ("mass: 18.0", "mass: 18.0\n    reduction_ratios: [160, 0]",
     "modules.Type4.reduction_ratios.1", 18, "positive integer"),
])
def test_rules(old: str, new: str, key_path: str, line: int, fragment: str) -> None:
    err = error(edit(old, new))
    assert err.dotted == key_path
    assert err.line == line
    assert fragment in err.message
    assert str(err).startswith(f"cat.yaml:{line}:")


def test_link_has_no_joint() -> None:
    err = error(edit("kind: R", "kind: L"))
    assert err.dotted == "modules.Type4.joint" and "unknown key 'joint'" in err.message


def test_needs_surfaces() -> None:
    text = edit("    layout: box\n", "").replace(
        "    surfaces:\n      6: {xyz: [0, 0, 180], rpy: [0, pi/2, 0]}\n", "")
    err = error(text)
    assert err.dotted == "modules.Type4" and "layout: box" in err.message


def test_explicit_surfaces_alone_and_override() -> None:
    only = edit("    layout: box\n", "")
    only = only.replace("default_surface: 1", "default_surface: 6")
    assert load(only)["Type4"].surface_codes == (6,)
    override = edit("6: {xyz", "2: {xyz")
    assert load(override)["Type4"].surface(2).xyz == (0, 0, 180)


def test_explicit_surfaces_equal_the_box_layout() -> None:
    explicit = edit("    layout: box\n", "").replace(
        "      6: {xyz: [0, 0, 180], rpy: [0, pi/2, 0]}\n",
        "      1: {xyz: [0,0,360], rpy: [0,0,0]}\n      2: {xyz: [90,0,270], rpy: [0, pi/2, 0]}\n"
        "      3: {xyz: [0,90,270], rpy: [0, pi/2, pi/2]}\n"
        "      4: {xyz: [-90,0,270], rpy: [0, pi/2, pi]}\n"
        "      5: {xyz: [0,-90,270], rpy: [0, pi/2, -pi/2]}\n")
    boxed = edit("      6: {xyz: [0, 0, 180], rpy: [0, pi/2, 0]}\n", "")
    assert load(explicit)["Type4"].surfaces == load(boxed)["Type4"].surfaces


def test_non_unit_axis_is_normalised_with_a_warning() -> None:
    with pytest.warns(AcdmWarning, match=r"cat.yaml:11: modules.Type4.joint.axis: .*\[0, 3, 4\]"):
        t = load(edit("axis: [0, 0, 1]", "axis: [0, 3, 4]"))["Type4"]
    assert t.joint is not None and t.joint.axis == (0, Fraction(3, 5), Fraction(4, 5))
    with pytest.warns(AcdmWarning, match="rounded"):
        t = load(edit("axis: [0, 0, 1]", "axis: [1, 1, 0]"))["Type4"]
    assert t.joint is not None
    assert math.hypot(*(float(c) for c in t.joint.axis)) == pytest.approx(1, abs=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load(BASE)  # a unit axis gives no warning


@pytest.mark.parametrize(("text", "expected"), [
    ("pi/2", Real(pi=Fraction(1, 2))), ("-pi/4", Real(pi=Fraction(-1, 4))),
    ("90 deg", Real(pi=Fraction(1, 2))), ("45°", Real(pi=Fraction(1, 4))),
    ("0.5", Real(Fraction(1, 2))),
])
def test_angle_expressions_are_exact(text: str, expected: Real) -> None:
    t = load(edit("rpy: [0, pi/2, 0]", f"rpy: [0, '{text}', 0]"))["Type4"]
    assert t.surface(6).rpy[1] == expected


@pytest.mark.parametrize(("speed", "rad_per_s"), [
    ("30 rpm", math.pi), ("3.1 rad/s", 3.1), ("90 deg/s", math.pi / 2), ("2", 2.0),
])
def test_rotary_speed_units(speed: str, rad_per_s: float) -> None:
    t = load(edit("max_speed: 30 rpm", f"max_speed: {speed}"))["Type4"]
    assert t.joint is not None and t.joint.max_speed == pytest.approx(rad_per_s, rel=1e-15)


LINEAR = """\
units: {length: cm}
modules:
  Slide:
    kind: D
    envelope: [12, 12, 40]
    layout: box
    joint: {range: [0, 30], max_speed: SPEED, rated_force: 800, peak_force: 2000}
    mass: 6
"""


@pytest.mark.parametrize(("speed", "cm_per_s"), [
    ("0.5 m/s", 50.0), ("500 mm/s", 50.0), ("20 cm/s", 20.0), ("20", 20.0),
])
def test_linear_module_and_speed_units(speed: str, cm_per_s: float) -> None:
    t = load(LINEAR.replace("SPEED", speed))["Slide"]
    assert t.kind is Kind.D and t.length_unit == "cm"
    assert t.joint is not None and t.joint.max_speed == pytest.approx(cm_per_s, rel=1e-15)
    assert (t.joint.lower, t.joint.upper) == (0, 30)
    assert t.surface().xyz == (0, 0, 40)
    assert t.mass.inertia_kgm2[2] == pytest.approx(6 / 12 * (0.12**2 + 0.12**2), rel=1e-12)


def test_linear_range_is_a_length() -> None:
    err = error(LINEAR.replace("SPEED", "1").replace("[0, 30]", "[0, 30 deg]"))
    assert err.dotted == "modules.Slide.joint.range" and "only allowed in an angle" in err.message
    err = error(LINEAR.replace("SPEED", "1 rpm"))
    assert err.dotted == "modules.Slide.joint.max_speed" and "rotary speed" in err.message


def test_json_catalog_with_lines(tmp_path: Path) -> None:
    data = {"modules": {"Tiny": {"kind": "L", "envelope": [40, 40, 50], "layout": "box",
                                 "mass": 0.2, "surfaces": {"7": {"xyz": [0, 0, 25]}}}}}
    file = tmp_path / "cat.json"
    file.write_text(json.dumps(data, indent=2), encoding="utf-8")
    cat = load_catalog(file)
    assert cat["Tiny"].surface(7).xyz == (0, 0, 25) and "Type1" in cat
    data["modules"]["Tiny"]["mass"] = -1  # type: ignore[index]
    file.write_text(json.dumps(data, indent=2), encoding="utf-8")
    with pytest.raises(CatalogError) as info:
        load_catalog(file)
    assert info.value.dotted == "modules.Tiny.mass" and info.value.line == 11
    assert info.value.path == str(file)


def test_mapping_catalog_errors_have_key_paths() -> None:
    with pytest.raises(CatalogError) as info:
        load_catalog({"modules": {"T": {"kind": "L", "envelope": [1, 1, 1], "layout": "box",
                                        "mass": math.nan}}})
    assert info.value.dotted == "modules.T.mass" and info.value.line is None
    assert "non-finite" in info.value.message


def test_merging_over_the_builtin_catalog() -> None:
    text = edit("  Type4:", "  Type1:")
    merged = load_catalog(text)
    assert merged.names == builtin_catalog().names
    assert merged["Type1"].mass.mass_kg == 18.0 and merged["Type2"] is builtin_catalog()["Type2"]
    extended = load_catalog(BASE)
    assert extended.names == (*builtin_catalog().names, "Type4")
    assert builtin_catalog()["Type1"].mass.mass_kg == 13.0
    chained = load_catalog(LINEAR.replace("SPEED", "1"), base=extended)
    assert chained.names[-2:] == ("Type4", "Slide")


@pytest.mark.parametrize(("text", "fragment"), [
    ("modules: [1, 2]", "modules: expected a mapping .key: value pairs., got a list"),
    ("- a\n", "top level must be a mapping"), ("modules: {T: [1]}", "T: expected a mapping"),
    ("modules: {a: !!python/object:os.system x}", "not allowed"), ("units: {}", "modules"),
    ("modules:\n  T: &a {kind: L}\n  U: *a\n  V: {<<: *a}", "merge keys"),
])
def test_bad_files_raise_catalog_errors(text: str, fragment: str) -> None:
    with pytest.raises(CatalogError, match=fragment):
        load(text)
