"""The numeric path of the search: chains equal to the robots', evaluations equal to the
robot path's."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from acdm.design.enumerate import enumerate_candidates
from acdm.design.evaluate import Problem, build_robot, evaluate, evaluate_many
from acdm.design.inventory import load_inventory
from acdm.design.numeric import numeric_kit
from acdm.design.signature import mechanism_signature
from acdm.design.task import load_task
from acdm.dynamics.bodies import Payload
from tests.design.helpers import SMALL, search_problem

EXAMPLES = "examples"


@pytest.mark.parametrize("name", sorted(SMALL))
def test_numeric_chain_is_the_robot(name: str) -> None:
    """Tool pose, module junctions, gravity torques with a payload, Jacobian and the
    kinematic signature of every candidate, against the robot built from its file."""
    inv = load_inventory(SMALL[name])
    kit = numeric_kit(inv)
    assert kit is not None
    rng = np.random.default_rng(1)
    g = np.array([0.3, -0.2, -9.80665])
    for c in enumerate_candidates(inv, prune=False):
        chain, robot = kit.chain(c), build_robot(inv, c)
        Q = rng.uniform(robot.qlim[0], robot.qlim[1], (3, robot.dof))
        F = chain.moved_frames(Q)
        assert np.allclose(chain.tool(F), robot.fkine(Q), atol=1e-9)
        for k in range(3):
            junctions = chain.points(F, chain.junction_joint, chain.junction_local)[k]
            assert np.allclose(junctions, robot.fkine_all(Q[k])[1:, :3, 3], atol=1e-9)
        tau = chain.gravload(Q, g, 2.5, np.array([5.0, 0.0, 20.0]))
        ref = robot.gravload(Q, payload=Payload(2.5, (5.0, 0.0, 20.0)), gravity=g)
        assert np.allclose(tau, ref, atol=1e-9)
        assert chain.signature == mechanism_signature(robot)
        assert np.array_equal(np.isnan(chain.rated), [lim.rated_effort is None
                                                     for lim in robot.limits])
        assert chain.reach == pytest.approx(robot.ik_context.branch().reach, rel=1e-12)


def _same(a, b) -> bool:  # type: ignore[no-untyped-def]
    return {**a.__dict__, "seconds": 0} == {**b.__dict__, "seconds": 0}


def test_batch_evaluation_is_the_robot_evaluation() -> None:
    """Every record of the search inventory (144 candidates) is the robot path's: field
    for field for the feasible ones, the same stage and reason for the others (but for
    the robot path's count of the further targets that failed: the batch does not try
    a candidate's targets after one it cannot reach)."""
    inv, task = search_problem()
    problem = Problem.of(inv, task)
    candidates = list(enumerate_candidates(inv))
    fast = evaluate_many(problem, candidates)
    slow = [evaluate(problem, c) for c in candidates]
    assert [e.key for e in fast] == [c.key for c in candidates]
    for a, b in zip(fast, slow, strict=True):
        if b.feasible:
            assert _same(a, b)
        else:
            assert not a.feasible and a.stage == b.stage
            assert a.reason.split(" (and ")[0] == b.reason.split(" (and ")[0]
    assert {e.stage for e in fast} >= {"ok", "ik"}


def test_example_task_with_poses_and_box() -> None:
    """The README example's task (a pose target, the workspace box, 5 kg): a sample of
    its candidates, record for record; the stage counts cover every kind of rejection
    the sample has, and some candidates are feasible."""
    inv = load_inventory(f"{EXAMPLES}/design-inventory.yaml")
    task = load_task(f"{EXAMPLES}/design-task.yaml")
    problem = Problem.of(inv, task)
    candidates = list(itertools.islice(enumerate_candidates(inv), 3, 6240, 37))
    fast = evaluate_many(problem, candidates)
    stages = set()
    for a, c in zip(fast, candidates, strict=True):
        b = evaluate(problem, c)
        stages.add(b.stage)
        assert a.feasible == b.feasible, (a, b)
        if b.feasible:
            assert _same(a, b), (a, b)
        elif a.stage == b.stage and "(and " not in b.reason:  # one target failed, alike
            assert a.reason == b.reason
    # (the batch ends a candidate at its first unreachable target, the robot path tries
    # more seeds on the others first: their reasons may name different targets)
    assert {"ok", "ik", "torque"} <= stages
    assert sum(e.feasible for e in fast) >= 1
