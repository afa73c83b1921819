"""Stacked numeric chains: the rows of many chains at once equal each chain alone."""

from __future__ import annotations

import numpy as np
import pytest

from acdm.design.enumerate import enumerate_candidates
from acdm.design.numeric import numeric_kit
from acdm.design.stacked import Stack, shape_key
from tests.design.helpers import SMALL, small_inventory


@pytest.mark.parametrize("name", sorted(SMALL))
def test_stack_rows_are_the_chains(name: str) -> None:
    """Frames, tool poses, junction points and gravity torques (with a payload) of
    every row of every shape, against :class:`NumericChain` one chain at a time; a
    chain may fill several rows."""
    inv = small_inventory(name)
    kit = numeric_kit(inv)
    assert kit is not None
    rng = np.random.default_rng(3)
    g = np.array([0.2, -0.1, -9.80665])
    com = np.array([5.0, -3.0, 20.0])
    groups: dict[tuple[bytes, int, int], list] = {}  # type: ignore[type-arg]
    for c in enumerate_candidates(inv, prune=False):
        chain = kit.chain(c)
        groups.setdefault(shape_key(chain), []).extend([chain, chain])
    assert groups
    for chains in groups.values():
        lo = np.stack([ch.lower for ch in chains])
        hi = np.stack([ch.upper for ch in chains])
        Q = rng.uniform(np.maximum(lo, -4.0), np.minimum(hi, 4.0))
        s = Stack(chains, Q)
        tau = s.gravload(g, 2.5, com)
        box = s.box_points()
        for r, ch in enumerate(chains):
            F = ch.moved_frames(Q[r:r + 1])
            assert np.allclose(s.frames[r], F[0], atol=1e-9)
            assert np.allclose(s.tool()[r], ch.tool(F)[0], atol=1e-9)
            mods = ch.points(F, ch.junction_joint, ch.junction_local)[0]
            assert np.allclose(box[r, 1:-1], mods, atol=1e-9)
            assert np.allclose(box[r, -1], ch.tool(F)[0, :3, 3], atol=1e-9)
            assert np.allclose(tau[r], ch.gravload(Q[r:r + 1], g, 2.5, com)[0], atol=1e-9)
