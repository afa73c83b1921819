"""Fixtures shared by the design tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from acdm.design.evaluate import Evaluation
from acdm.design.inventory import load_inventory
from acdm.design.runner import run_search
from acdm.design.store import Store
from acdm.design.task import load_task

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
#: The README example: 6,240 distinct candidates, four objectives.
README_INVENTORY = EXAMPLES / "design-inventory.yaml"
README_TASK = EXAMPLES / "design-task.yaml"


@pytest.fixture(scope="session")
def exhaustive(tmp_path_factory: pytest.TempPathFactory) -> list[Evaluation]:
    """Every record of the exhaustive single-process search of the README example, in
    the store's order, run once per session (per xdist worker): the reference of the
    evolutionary search (test_evolve.py) and of the cluster run (test_cluster.py)."""
    db = tmp_path_factory.mktemp("exhaustive") / "all.db"
    run_search(load_inventory(README_INVENTORY), load_task(README_TASK), db,
               single_process=True)
    with Store(db, readonly=True) as s:
        return s.results()
