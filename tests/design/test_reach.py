"""The reach screen of the batch evaluation (acdm.design.reach): the array test marks
every chain the IK's own bounds exclude a target of, and those bounds name the target."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Problem
from acdm.design.numeric import numeric_kit
from acdm.design.reach import beyond_reach, may_be_beyond, point_text
from acdm.design.task import load_task
from tests.design.helpers import small_inventory


@pytest.mark.parametrize("name", ["linear-axis", "two-links-tool-offset"])
def test_an_unmarked_chain_has_no_target_out_of_reach(name: str) -> None:
    inv = small_inventory(name)
    kit = numeric_kit(inv)
    assert kit is not None
    chains = [kit.chain(c) for c in enumerate_candidates(inv, prune=False)]
    reach = np.array([ch.reach for ch in chains])
    # Targets around the chains' reach bounds: each out of reach of some chains only.
    radii = np.quantile(reach, [0.2, 0.5, 0.8]).tolist()
    targets = [{"name": f"t{k}", "xyz": [0.6 * r, 0.0, 0.8 * r]} for k, r in enumerate(radii)]
    problem = Problem.of(inv, load_task({"name": "reach", "targets": targets}))
    marked = may_be_beyond(chains, problem)
    excluded = 0
    for ch, m in zip(chains, marked, strict=True):
        why = beyond_reach(ch, problem)
        assert m or not why, why  # sound: what the IK's bounds exclude is marked
        excluded += bool(why)
        for i, (stage, reason) in why.items():
            t = problem.task.targets[i]
            assert stage in ("reach", "ik")
            assert reason.startswith(f"{t.name} at {point_text(t.pose[:3, 3])} "
                                     f"{inv.length_unit} was not reached: ")
    assert 0 < excluded <= marked.sum() < len(chains)  # the mark discriminates
    far = Problem.of(inv, load_task({"name": "far", "targets": [
        {"name": "far", "xyz": [0.0, 0.0, 10 * reach.max()]}]}))
    assert may_be_beyond(chains, far).all()
    assert all(beyond_reach(ch, far)[0][0] == "reach" for ch in chains)


def test_an_empty_batch_marks_nothing() -> None:
    inv = small_inventory("linear-axis")
    kit = numeric_kit(inv)
    assert kit is not None
    chains = [kit.chain(c) for c in enumerate_candidates(inv, prune=False)][:3]
    problem = Problem.of(inv, load_task({"name": "none", "targets": [{"xyz": [1, 2, 3]}]}))
    assert may_be_beyond([], problem).shape == (0,)
    assert may_be_beyond(chains, problem).dtype == np.bool_


def test_point_text() -> None:
    assert point_text(np.array([1.0, -0.000123456, 12345.6])) == "(1, -0.0001235, 1.235e+04)"
