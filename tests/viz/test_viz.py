"""The PNG and the GIF: produced, valid headers, sizes, frame counts."""

from __future__ import annotations

import struct
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from acdm.dynamics import Payload
from acdm.errors import ModelError
from acdm.viz import animate, plot_joints
from acdm.viz.animation import frame_indices
from tests.dynamics.helpers import example


def _png_size(path: Path) -> tuple[int, int]:
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and data[12:16] == b"IHDR"
    width, height = struct.unpack(">II", data[16:24])
    return width, height


def test_joint_plot_png(tmp_path: Path) -> None:
    robot = example("scara-4dof")
    tr = robot.jtraj([0, 0, 0, 0], [0.5, -0.5, 100, 1.0], duration=0.3, rate=50)
    res = robot.simulate(tr, payload=Payload(1.0))
    assert not res.ok  # too fast: failing samples get marked
    out = plot_joints(res, tmp_path / "a" / "joints.png", dpi=50)
    width, height = _png_size(out)
    assert (width, height) == (round((2.9 * 4 + 0.6) * 50), round(7.6 * 50))


def test_motion_gif(tmp_path: Path) -> None:
    robot = example("torso-two-arms")
    tr = robot.jtraj(np.zeros(robot.dof), np.full(robot.dof, 0.5), rate=50)
    out = animate(robot, tr.t, tr.q, tmp_path / "motion.gif", max_frames=4, size_in=2, dpi=40)
    assert out.read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    with Image.open(out) as im:
        assert im.size == (80, 80) and im.n_frames == 4


def test_frame_indices() -> None:
    assert frame_indices(100, 60)[0] == 0 and frame_indices(100, 60)[-1] == 99
    assert len(frame_indices(100, 60)) == 60 and len(frame_indices(7, 60)) == 7
    with pytest.raises(ModelError):
        frame_indices(5, 0)


def test_animate_needs_samples(tmp_path: Path) -> None:
    robot = example("scara-4dof")
    with pytest.raises(ModelError, match="one time per sample"):
        animate(robot, [0.0, 1.0], np.zeros((3, 4)), tmp_path / "m.gif")
