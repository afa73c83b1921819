"""The batched loop-closure Newton (acdm.parallel.batch) against the one-start solver
of acdm.parallel.fk.forward: from the same random starts, the same solutions."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.parallel import batch
from acdm.parallel import fk as pfk
from tests.parallel.helpers import robot


@pytest.mark.parametrize("name", ["five-bar", "delta", "arm-parallel-wrist"])
def test_batch_solves_as_forward_does(name: str) -> None:
    r = robot(name)
    mech = r.mechanism
    m = mech.model
    q = np.zeros(m.n_joints)
    act = list(m.actuated_joints)
    q[act] = mech.reference.q[act]
    q0, X0 = batch.random_starts(m, q, mech.reference.q, 16, np.random.default_rng(3))
    starts = [(q0[i], X0[i]) for i in range(16)]
    many = batch.forward_batch(m, q, starts, limits=mech.limits)
    one = pfk.forward(m, q, starts, limits=mech.limits)
    assert sum(a.converged for a in one) >= 4
    for a, b in zip(many, one, strict=True):
        assert a.converged == b.converged
        if a.converged:
            assert np.abs(a.X - b.X).max() <= 1e-8 * m.scale
            assert np.abs(a.q - b.q).max() <= 1e-8 * m.scale
            assert a.violations == b.violations
            assert a.error <= 1e-9


def test_random_starts_put_the_platforms_where_a_leg_puts_them() -> None:
    r = robot("stacked-3rpr")
    m = r.mechanism.model
    q, X = batch.random_starts(m, r.mechanism.reference.q, r.mechanism.reference.q, 5,
                               np.random.default_rng(0), offset=1)
    for i in range(5):
        choice = tuple(m.arcs_of(p)[(1 + i) % len(m.arcs_of(p))] for p in range(m.n_platforms))
        assert np.allclose(X[i], m.platform_poses(q[i], choice), atol=1e-9)


@pytest.mark.parametrize("name", ["five-bar", "delta"])
def test_arc_columns_pair_each_arc_joint_with_its_unknown(name: str) -> None:
    m = robot(name).mechanism.model
    free = tuple(j for j in range(m.n_joints) if j not in set(m.actuated_joints))[::-1]
    cols = batch.arc_columns(m, free)
    assert len(cols) == len(m.arcs)
    for arc, (local, unknown) in zip(m.arcs, cols, strict=True):
        assert local.dtype == np.int64 and unknown.dtype == np.int64
        assert [arc.joints[k] for k in local] == [free[u] for u in unknown]
        assert sorted(arc.joints[k] for k in local) == sorted(set(arc.joints) & set(free))
