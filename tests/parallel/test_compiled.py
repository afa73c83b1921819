"""The compiled chain equals the chain's own FK and Jacobian."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.kinematics.chain import Chain, fk
from acdm.kinematics.jacobian import jacob0
from acdm.kinematics.steps import MDH, Fixed, Prismatic, Revolute
from acdm.parallel.compiled import CompiledChain

angle = st.floats(-3.0, 3.0)
length = st.floats(-200.0, 200.0)
step = st.one_of(
    st.builds(lambda a, b, c, d, j: MDH(a, b, c, d, joint=j), angle, length, angle, length,
              st.sampled_from(["R", "D", None])),
    st.builds(lambda x, r: Fixed(xyz=(x, -x / 2, 3.0), rpy=(r, -r, r / 3)), length, angle),
    st.builds(lambda t, x: Revolute(axis=(np.cos(t), np.sin(t), 0.0), point=(x, 1.0, -x)),
              angle, length),
    st.builds(lambda t: Prismatic(axis=(0.0, np.cos(t), np.sin(t))), angle),
)


@settings(max_examples=60, deadline=None)
@given(st.lists(step, min_size=0, max_size=7), st.integers(0, 2**31))
def test_compiled_chain_matches_fk_and_jacobian(steps: list[object], seed: int) -> None:
    chain = Chain(tuple(steps))  # type: ignore[arg-type]
    c = CompiledChain.of(chain)
    q = np.random.default_rng(seed).uniform(-2.0, 2.0, chain.dof)
    T, J = c.jacobian(q)
    assert np.abs(T - fk(chain, q)).max() <= 1e-9
    if chain.dof:
        assert np.abs(J - jacob0(chain, q)).max() <= 1e-9
