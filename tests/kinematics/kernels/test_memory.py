"""Batched FK allocates little beyond its output (numpy allocations are traced)."""

from __future__ import annotations

import tracemalloc

import numpy as np

from acdm.kinematics.kernels import backend
from tests.kinematics.kernels.conftest import ROBOTS, random_q


def test_batched_fk_of_a_million_poses_peaks_below_twice_its_output(
        kernels: backend.Kernels) -> None:
    _, r = next((name, r) for name, r in ROBOTS if name == "paper-6dof")
    q = random_q(r, 1_000_000, seed=9)
    r.fkine(q[:10])  # load the kernels outside the traced region
    tracemalloc.start()
    try:
        T = r.fkine(q)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert T.shape == (1_000_000, 4, 4)
    assert peak <= 2 * T.nbytes, (peak, T.nbytes, backend.active().name)
    np.testing.assert_allclose(T[123], r.fkine(q[123]), rtol=0, atol=1e-12 * 1e3)
