"""Any configuration of the built-in modules: the derived D-H table and an outside
library (pinocchio) agree with acdm's FK from module geometry."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from acdm.errors import NotSupportedError
from acdm.io.robot_file import load_description
from acdm.kinematics.chain import fk
from acdm.kinematics.transforms import is_rotation
from acdm.robot import Robot
from tests.kinematics.pin_model import fk_pin
from tests.kinematics.robots import robot, robot_mappings

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def _open_chain(path: Path) -> bool:
    """True for serial and tree examples (closed chains have their own tests)."""
    text = path.read_text(encoding="utf-8")
    if "expression:" not in text:
        return False  # a catalog, inventory or task file
    try:
        Robot(load_description(path)).model  # noqa: B018 - builds the model
    except NotSupportedError:
        return False
    return True


ROBOTS = sorted(p.stem for p in EXAMPLES.glob("*.yaml") if _open_chain(p))


def _scale(T: np.ndarray) -> float:
    return max(1.0, float(np.abs(T[..., :3, 3]).max()))


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=robot_mappings(), seed=st.integers(0, 2**32 - 1))
def test_random_configurations(data: dict[str, Any], seed: int) -> None:
    r = robot(data)
    q = np.random.default_rng(seed).uniform(-4, 4, (3, r.dof))
    T = r.fkine(q)
    assert np.isfinite(T).all() and all(is_rotation(M, tol=1e-12) for M in T)
    # the modified D-H table derived from the geometry gives the same FK (1e-9 mm)
    assert np.abs(fk(r.dh_table().to_chain(), q) - T).max() <= 1e-9
    # pinocchio on the same chain: 1e-12 relative
    assert np.abs(fk_pin(r.model.chain(), q) - T).max() <= 1e-12 * _scale(T)


@pytest.mark.parametrize("name", ROBOTS)
def test_example_robots_against_pinocchio(name: str) -> None:
    r = Robot(load_description(EXAMPLES / f"{name}.yaml"))
    rng = np.random.default_rng(7)
    q = rng.uniform(r.qlim[0], r.qlim[1], (1000, r.dof))
    for ee in range(len(r.end_effectors)):
        key = ee if len(r.end_effectors) > 1 else None
        T = r.fkine(q, key)
        ref = fk_pin(r.model.chain(key), q[:, list(r.model.joints(key))])
        assert np.abs(ref - T).max() <= 1e-12 * _scale(T)
        assert np.abs(fk(r.dh_table(key).to_chain(), q[:, list(r.model.joints(key))]) - T
                      ).max() <= 1e-9
