"""The scratch views of one block (acdm.ik.kernels.scratch), called from a kernel as the
solvers call them: the entries they show and write are the block's."""

from __future__ import annotations

import numpy as np
import pytest

numba = pytest.importorskip("numba")

from acdm.ik.kernels.scratch import ivec, mat, uvec, vec  # noqa: E402


@numba.njit(cache=False)
def _views(base):  # type: ignore[no-untyped-def]
    v, m = vec(base, 2, 3), mat(base, 2, 2, 3)
    out = np.empty(9)
    out[:3] = v
    out[3:] = m.ravel()
    iv = ivec(base, 0, 1)
    iv[0] = 7  # the bits of int64 7 in base[0]
    uv = uvec(base, 1, 1)
    uv[0] = np.uint64(3)
    return out


def test_the_views_show_and_write_the_blocks_entries() -> None:
    base = np.arange(8.0)
    out = _views(base)
    assert out[:3].tolist() == [2.0, 3.0, 4.0]
    assert out[3:].tolist() == [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
    assert base[:1].view(np.int64)[0] == 7 and base[1:2].view(np.uint64)[0] == 3
    assert base[2:].tolist() == [2.0, 3.0, 4.0, 5.0, 6.0, 7.0]
