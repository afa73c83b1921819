"""The built-in catalog against the paper's Table 1 (acdm.catalog.builtin)."""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from acdm.algebra.ast import Kind
from acdm.catalog import builtin_catalog
from acdm.catalog.layout import box_layout
from acdm.exact import Real

# Table 1 of the paper (cleaned, ACDM-SPEC §2) and the appearance sizes / weights.
TABLE_1 = {
    #        rated N·m, peak N·m, kg,  rpm, ratios,         envelope mm
    "Type1": (580, 1300, 13.0, 35, (160, 120), (146, 146, 293)),
    "Type2": (220, 750, 8.5, 70, (160, 120), (110, 110, 221)),
    "Type3": (100, 420, 5.5, 80, (160, 120, 100), (90, 90, 181)),
}


@pytest.mark.parametrize("name", sorted(TABLE_1))
def test_joint_types_match_table_1(name: str) -> None:
    rated, peak, kg, rpm, ratios, envelope = TABLE_1[name]
    t = builtin_catalog()[name]
    assert t.kind is Kind.R and t.length_unit == "mm"
    assert t.envelope == envelope
    assert t.mass.mass_kg == kg
    assert t.joint is not None
    assert t.joint.rated_effort == rated and t.joint.peak_effort == peak
    assert t.joint.max_speed * 60 / (2 * math.pi) == pytest.approx(rpm, rel=1e-15)
    assert t.joint.max_speed == float(Real(pi=Fraction(rpm, 30)))
    assert t.reduction_ratios == ratios
    assert t.voltage_v == 48
    assert t.interfaces == ("RS232", "CANopen", "USB")
    assert t.repeatability_deg == pytest.approx(0.002, rel=1e-12)
    assert (t.joint.lower, t.joint.upper) == (Real(pi=-2), Real(pi=2))  # "> 360°"
    assert float(t.joint.upper - t.joint.lower) > 2 * math.pi
    assert t.joint.axis == (0, 0, 1) and t.joint.point == (0, 0, 0)
    assert "Table 1" in t.source


@pytest.mark.parametrize("name", ["Type1", "Type2", "Type3", "Link100", "Linear150",
                                  "Linear300"])
def test_com_at_geometric_centre_and_box_layout(name: str) -> None:
    t = builtin_catalog()[name]
    assert t.mass.com == (0.0, 0.0, t.envelope[2] / 2)
    assert t.surfaces == box_layout(t.envelope) and t.default_surface == 1


def test_link_module() -> None:
    link = builtin_catalog()["Link100"]
    assert link.kind is Kind.L and link.joint is None
    assert link.mass.mass_kg == 0.8
    assert link.surface().xyz == (0, 0, 100)  # effective length: mount face to top face
    assert "assumption" in link.source


@pytest.mark.parametrize(("name", "stroke"), [("Linear150", 150), ("Linear300", 300)])
def test_linear_modules_are_marked_assumptions(name: str, stroke: int) -> None:
    t = builtin_catalog()[name]
    assert t.kind is Kind.D and t.joint is not None
    assert (t.joint.lower, t.joint.upper) == (0, stroke)
    assert t.joint.max_speed == 500.0  # 0.5 m/s in mm/s
    assert t.joint.peak_effort > t.joint.rated_effort
    assert "assumption" in t.source


def test_catalog_is_cached_and_ordered() -> None:
    assert builtin_catalog() is builtin_catalog()
    assert builtin_catalog().names == ("Type1", "Type2", "Type3", "Link100", "Linear150",
                                       "Linear300")
