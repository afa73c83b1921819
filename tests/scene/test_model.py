"""The scene model's helpers (:mod:`acdm.scene.model`)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.scene.model import RobotScene, label_spot

point = st.tuples(*[st.floats(-100, 100, allow_nan=False)] * 3)


def spot_one_by_one(pos: np.ndarray, scene: RobotScene) -> np.ndarray:
    """The rule as the docstring says it: moved up by 6 % of the size until no earlier
    label is closer than 5 %, at most 20 times (each distance on its own)."""
    out = np.array(pos, dtype=np.float64)
    for _ in range(20):
        if all(np.linalg.norm(out - p) >= 0.05 * scene.scale for p, _ in scene.labels):
            break
        out[2] += 0.06 * scene.scale
    return out


@settings(max_examples=60, deadline=None)
@given(st.lists(point, max_size=30), point, st.floats(1.0, 500.0))
def test_label_spot_moves_up_past_every_earlier_label(earlier: list[tuple[float, ...]],
                                                      pos: tuple[float, ...],
                                                      scale: float) -> None:
    scene = RobotScene([], [], [], [], [], [(np.array(p), "x") for p in earlier], [], scale)
    got = label_spot(np.array(pos), scene)
    assert np.array_equal(got, spot_one_by_one(np.array(pos), scene))
    assert got[0] == pos[0] and got[1] == pos[1] and got[2] >= pos[2]


def test_a_crowded_spot_is_moved_and_a_free_one_kept() -> None:
    scene = RobotScene([], [], [], [], [], [(np.zeros(3), "a")], [], 100.0)
    assert np.array_equal(label_spot(np.array([0.0, 0.0, 1.0]), scene), [0.0, 0.0, 7.0])
    assert np.array_equal(label_spot(np.array([10.0, 0.0, 0.0]), scene), [10.0, 0.0, 0.0])
