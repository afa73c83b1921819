"""The general mode search as it was before the fast paths (the reference they are
compared with): ``fkine``'s ordinary starts, then batches of 64 random joint-space
starts in the full coordinates (joints and every platform pose), until two batches in a
row find no new mode. Each batch is solved by
:func:`acdm.parallel.batch.forward_batch`, which gives :func:`acdm.parallel.fk.forward`'s
solutions start by start (``tests/parallel/test_batch.py``) ten times faster; the
``one_by_one`` flag runs ``forward`` itself."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from acdm.parallel import fk as pfk
from acdm.parallel.batch import forward_batch

Array = NDArray[np.float64]


def oracle_modes(robot: object, q_act: Array, seed: int = 0, max_batches: int = 20,
                 one_by_one: bool = False) -> tuple[pfk.Assembly, ...]:
    """Every distinct mode (valid and rejected) the old search finds."""
    mech = robot.mechanism  # type: ignore[attr-defined]
    m = mech.model
    q = np.zeros(m.n_joints)
    q[list(m.actuated_joints)] = q_act
    rng = np.random.default_rng(seed)
    starts = pfk.fk_starts(m, q, mech.reference, [], 8, closed=mech.closed_forms, rng=rng)
    solutions = pfk.forward(m, q, starts, limits=mech.limits)
    found: list[pfk.Assembly] = []
    quiet = 0
    for _ in range(max_batches):
        before = len(found)
        batch = [pfk.random_start(m, q, mech.reference, k, rng) for k in range(64)]
        solve = pfk.forward if one_by_one else forward_batch
        found = list(pfk.distinct([*found, *solve(m, q, batch, limits=mech.limits)], m))
        quiet = quiet + 1 if len(found) == before else 0
        if quiet >= 2:
            break
    return pfk.distinct([*solutions, *found], m)
