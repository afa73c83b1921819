"""Kinematics-only catalog types (issue 30, point 4): kind and geometry are all a type
needs; the joint, its range, its ratings and the mass default as documented, unknown
values stay unknown, and the analyses that need them say so."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.catalog.user import load_catalog
from acdm.errors import ModelError
from acdm.io.robot_writer import catalog_mapping, dump_yaml

CATALOG = """units: {length: mm}
modules:
  J: {kind: R, envelope: [80, 80, 120], layout: box}
  S: {kind: D, envelope: [60, 60, 300], layout: box}
  B: {kind: L, envelope: [60, 60, 200], layout: box}
  M: {kind: R, envelope: [80, 80, 120], layout: box, mass: 2.5,
      joint: {range: [-90 deg, 90 deg], rated_torque: 40}}
"""


def files(tmp_path: Path, types: str = "R1: {type: J}, L2: {type: B}, R3: {type: M}, "
          "D4: {type: S}") -> Path:
    (tmp_path / "cat.yaml").write_text(CATALOG)
    robot = tmp_path / "robot.yaml"
    robot.write_text(f"name: kin\ncatalogs: [cat.yaml]\nexpression: R1 · L2 · R3 · D4\n"
                     f"modules: {{{types}}}\n")
    return robot


def test_defaults_and_unknowns(tmp_path: Path) -> None:
    files(tmp_path)
    cat = load_catalog(tmp_path / "cat.yaml")
    j, s, m = cat["J"], cat["S"], cat["M"]
    assert j.joint is not None and s.joint is not None and m.joint is not None
    assert [float(j.joint.lower), float(j.joint.upper)] == [-math.pi, math.pi]
    assert [float(v) for v in j.joint.axis] == [0, 0, 1]
    assert [float(s.joint.lower), float(s.joint.upper)] == [0, 300]  # the envelope's z
    assert (j.joint.max_speed, j.joint.rated_effort, j.joint.peak_effort) == (None, None, None)
    assert not j.mass_known and not s.mass_known and not cat["B"].mass_known
    assert m.mass_known and m.mass.mass_kg == 2.5 and m.joint.rated_effort == 40
    assert m.joint.peak_effort is None


def test_kinematics_work_and_dynamics_say_what_is_missing(tmp_path: Path) -> None:
    r = acdm.load(files(tmp_path))
    # the box layout stacks the envelopes: 120 + 200 + 120 + 300 mm, and D4 moves up
    assert r.fkine([0.0, 0.0, 30.0])[:3, 3] == pytest.approx([0, 0, 770])
    assert r.qlim[1].tolist() == pytest.approx([math.pi, math.radians(90), 300])
    assert not bool(r.in_collision(np.zeros(3)))
    with pytest.raises(ModelError, match="mass of type J is unknown"):
        r.rne(np.zeros(3), np.zeros(3), np.zeros(3))


def test_unknowns_survive_the_catalog_writer(tmp_path: Path) -> None:
    files(tmp_path)
    cat = load_catalog(tmp_path / "cat.yaml")
    again = tmp_path / "again.yaml"
    again.write_text(dump_yaml(catalog_mapping([cat[n] for n in ("J", "S", "M")], "mm")))
    back = load_catalog(again)
    assert not back["J"].mass_known and back["M"].mass_known
    assert back["J"].joint is not None and back["J"].joint.rated_effort is None
    assert back["S"].joint is not None and float(back["S"].joint.upper) == 300
