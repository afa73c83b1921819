"""Numeric candidates refuse a module type whose mass is unknown (a kinematics-only
catalog type) instead of computing with 0 kg."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from acdm.design.enumerate import enumerate_candidates
from acdm.design.inventory import load_inventory
from acdm.design.numeric import numeric_kit
from acdm.errors import CatalogError

CATALOG = """units: {length: mm}
modules:
  J: {kind: R, envelope: [80, 80, 120], layout: box%s}
  B: {kind: L, envelope: [60, 60, 200], layout: box, mass: 0.5}
"""


def _inventory(tmp_path: Path, mass: str) -> object:
    (tmp_path / "cat.yaml").write_text(CATALOG % mass, "utf-8")
    inv = tmp_path / "inv.yaml"
    inv.write_text("name: kin\nunits: {length: mm}\ncatalogs: [cat.yaml]\n"
                   "modules: {J: 2, B: 1}\ndof: 2\nmodule_count: {min: 2, max: 3}\n", "utf-8")
    return load_inventory(inv)


def test_an_unknown_mass_is_refused_naming_the_type_and_the_key(tmp_path: Path) -> None:
    """The error names the catalog file that defines the type, ``modules.J`` and its
    line (3: after ``units`` and ``modules:``)."""
    inv = _inventory(tmp_path, "")
    with pytest.raises(CatalogError) as err:
        numeric_kit(inv)  # type: ignore[arg-type]
    text = str(err.value)
    assert "'J'" in text and "mass is unknown" in text and "'mass:'" in text
    assert "'B'" not in text  # B gives its mass
    assert err.value.path == str(tmp_path / "cat.yaml")
    assert err.value.key_path == ("modules", "J") and err.value.line == 3
    assert "cat.yaml" in text and "3" in text


def test_a_given_mass_is_used(tmp_path: Path) -> None:
    inv = _inventory(tmp_path, ", mass: 2.0")
    kit = numeric_kit(inv)  # type: ignore[arg-type]
    assert kit is not None and kit.types["J"].mass == 2.0
    tau = []
    for c in enumerate_candidates(inv):  # type: ignore[arg-type]
        chain = kit.chain(c)
        assert chain.body_mass.tolist() == [kit.types[t].mass for t in c.types]
        tau.append(np.abs(chain.gravload(np.array([[0.3, 0.4]]),
                                         np.array([9.81, 0.0, 0.0]))).max())
    assert max(tau) > 1e-3  # the weights act: 0 kg would give no torque at all
