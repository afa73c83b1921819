"""The merge of repeated solutions (:func:`acdm.ik.closed.dispatch.unique_rows`): the
same rows kept as the plain pairwise loop, for many rows too (the whole-turn variants
of a singular pose's sampled solutions), and the paper robot's singular home pose
solved in seconds (it took minutes when the merge compared every pair)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import acdm
from acdm.ik.closed.dispatch import unique_rows

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def pairwise(q: np.ndarray, exact: np.ndarray, tol: float) -> list[int]:
    """The reference: each row against every row kept before it."""
    keep: list[int] = []
    for i in np.argsort(~exact, kind="stable").tolist():
        if not keep or bool(np.all(np.max(np.abs(q[keep] - q[i]), axis=1) > tol)):
            keep.append(i)
    return sorted(keep)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 300), dof=st.integers(1, 7),
       tol=st.sampled_from([1e-9, 1e-7, 1e-5]))
def test_the_rows_kept_are_the_pairwise_loops(seed: int, n: int, dof: int,
                                              tol: float) -> None:
    rng = np.random.default_rng(seed)
    base = rng.uniform(-3, 3, (int(rng.integers(1, 30)), dof))
    q = base[rng.integers(0, len(base), n)]
    q = q + rng.normal(0, 1, (n, dof)) * rng.choice([0, tol / 10, tol / 2, tol, 2 * tol],
                                                    (n, 1))
    q[rng.random(n) < 0.3, rng.integers(0, dof)] += 2 * np.pi  # whole-turn variants
    exact = rng.random(n) < 0.5
    assert unique_rows(q, exact, tol) == pairwise(q, exact, tol)


def test_the_singular_home_pose_of_the_paper_robot() -> None:
    """At ``q = 0`` joints 4 and 6 are aligned: a continuum of solutions, sampled by the
    search and flagged singular, each with its whole turns in the ±2π ranges."""
    robot = acdm.load(EXAMPLES / "paper-6dof.yaml")
    T = robot.fkine(np.zeros(6))
    s = robot.ikine_all(T, np.zeros(6))
    assert len(s) > 1000 and s.singular.all() and s.exact.all()
    assert len(unique_rows(s.q, s.exact, 1e-7)) == len(s)  # already merged
    reach = robot.ik_context.branch(None).length_scale
    rows = s.q[np.random.default_rng(0).choice(len(s), 50, replace=False)]
    F = robot.fkine(rows)
    assert np.abs(F[:, :3, 3] - T[:3, 3]).max() <= 1e-9 * reach
    assert np.abs(F[:, :3, :3] - T[:3, :3]).max() <= 1e-9
    assert np.allclose(s.q[0], 0.0, atol=1e-6)  # nearest to q0 first: q0 itself
