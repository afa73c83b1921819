"""Fuzzing the readers of user files: robot files, catalogs, design inventories and
tasks, URDF and D-H tables. Damaged input raises an AcdmError (or loads), in bounded
time, and a robot that loads computes a finite pose or an AcdmError."""

from __future__ import annotations

import json
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from hypothesis import given
from hypothesis import strategies as st

import acdm
from acdm.catalog import load_catalog
from acdm.design import load_inventory, load_task
from acdm.errors import AcdmError
from acdm.io.dh_import import import_dh_table
from acdm.io.urdf_import import import_urdf
from tests.fuzzing import fuzz, time_limit

from .mutations import damaged_data, edited_text

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROBOTS = ["paper-6dof.yaml", "arm-6dof.yaml", "torso-two-arms.yaml", "five-bar.yaml",
          "scara-4dof.yaml"]
TEXTS = {name: (EXAMPLES / name).read_text(encoding="utf-8") for name in ROBOTS}
CATALOG = (EXAMPLES / "catalog-user.yaml").read_text(encoding="utf-8")
URDF = acdm.load(EXAMPLES / "arm-6dof.yaml").to_urdf()
DH_TABLE = "alpha,a,d,theta,kind\n0,0,420,0,R\npi/2,0,0,pi/2,R\npi,254,0,pi/2,R\n"


def use(result: Any) -> None:
    """What a user does first with a robot; results must be finite."""
    if isinstance(result, acdm.Robot):
        q = np.zeros(result.dof)
        T = result.fkine(q, 0 if len(result.end_effectors) > 1 else None)
        assert np.isfinite(T).all()
        if result.kind == "serial":
            result.dh_table()
    elif isinstance(result, acdm.ParallelRobot):
        assert result.dof >= 0


def only_acdm_errors(load: Any, source: Any) -> None:
    with time_limit(), warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            use(load(source))
        except AcdmError as error:
            str(error)  # renders


@pytest.fixture(scope="module", autouse=True)
def _warm() -> None:
    acdm.load(EXAMPLES / "paper-6dof.yaml").fkine(np.zeros(6))  # compile the kernels once


@fuzz(60)
@given(st.sampled_from(ROBOTS).flatmap(lambda name: edited_text(TEXTS[name])))
def test_edited_robot_files(text: str) -> None:
    only_acdm_errors(acdm.load, text if "\n" in text else text + "\n")


@fuzz(60)
@given(st.sampled_from(ROBOTS).flatmap(
    lambda name: damaged_data(yaml.safe_load(TEXTS[name]))))
def test_damaged_robot_data(data: dict[str, Any]) -> None:
    only_acdm_errors(acdm.load, data)
    only_acdm_errors(acdm.load, json.dumps(data) + "\n")  # the same as YAML/JSON text


@fuzz(60)
@given(edited_text(CATALOG) | damaged_data(yaml.safe_load(CATALOG)).map(json.dumps))
def test_damaged_catalogs(text: str) -> None:
    only_acdm_errors(load_catalog, text + "\n")


@fuzz(30)
@given(damaged_data(yaml.safe_load((EXAMPLES / "design-inventory.yaml").read_text())))
def test_damaged_design_inventories(data: dict[str, Any]) -> None:
    only_acdm_errors(load_inventory, data)


@fuzz(30)
@given(damaged_data(yaml.safe_load((EXAMPLES / "design-task.yaml").read_text())))
def test_damaged_design_tasks(data: dict[str, Any]) -> None:
    only_acdm_errors(load_task, data)


@fuzz(60)
@given(edited_text(URDF))
def test_edited_urdf(text: str) -> None:
    def load(t: str) -> Any:
        return acdm.Robot(import_urdf("fuzz.urdf", text=t).description)

    only_acdm_errors(load, text)


@fuzz(40)
@given(edited_text(DH_TABLE))
def test_edited_dh_tables(text: str) -> None:
    def load(t: str) -> Any:
        return acdm.Robot(import_dh_table("fuzz.csv", text=t))

    only_acdm_errors(load, text)
