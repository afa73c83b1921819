"""Pictures of a motion among obstacles: the GIF has the frames and size asked for, the
robot moves in it, obstacles and goals show, the still carries its text."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import acdm
from acdm.catalog.parts import Shape, translation
from acdm.description.obstacles import Obstacle
from acdm.errors import ModelError
from acdm.viz.solution_plot import q_at, save_solution_gif, save_solution_still
from acdm.viz.world_scene import OBSTACLE_ALPHA, OBSTACLE_COLOUR, World

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
T = np.array([0.0, 1.0, 2.0])
Q = np.array([[0.0] * 6, [0.8, -0.5, 0.6, 0.0, 0.4, 0.0], [1.6, -0.8, 0.9, 0.0, 0.6, 0.0]])


@pytest.fixture(scope="module")
def arm() -> acdm.Robot:
    robot = acdm.load(EXAMPLES / "arm-6dof.yaml")  # mm
    assert isinstance(robot, acdm.Robot)
    return robot


def _frames(path: Path) -> list[np.ndarray]:
    with Image.open(path) as im:
        out = []
        for k in range(im.n_frames):
            im.seek(k)
            out.append(np.asarray(im.convert("RGB"), dtype=np.int16))
        return out


def _rgb(path: Path) -> np.ndarray:
    with Image.open(path) as im:
        return np.asarray(im.convert("RGB"), dtype=np.int16)


def test_q_at_interpolates_and_holds_the_ends() -> None:
    out = q_at(T, Q, [0.5, 1.0, -3.0, 9.0])
    np.testing.assert_allclose(out[0], (Q[0] + Q[1]) / 2)
    np.testing.assert_allclose(out[1], Q[1])
    np.testing.assert_allclose(out[2], Q[0])
    np.testing.assert_allclose(out[3], Q[2])


def test_gif_has_the_frames_and_size_asked_for(arm: acdm.Robot, tmp_path: Path) -> None:
    # more frames than samples: the joint values are interpolated in time
    gif = save_solution_gif(arm, T, Q, tmp_path / "m.gif", frames=7, size_px=(320, 240))
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames == 7 and im.size == (320, 240)


def test_the_robot_moves_between_frames_and_not_when_still(arm: acdm.Robot,
                                                           tmp_path: Path) -> None:
    moving = _frames(save_solution_gif(arm, T, Q, tmp_path / "a.gif", frames=3,
                                       size_px=(300, 300)))
    still = _frames(save_solution_gif(arm, T, np.repeat(Q[:1], 3, axis=0),
                                      tmp_path / "b.gif", frames=3, size_px=(300, 300)))
    body = slice(60, None)  # below the title, which carries the time

    def changed(a: np.ndarray, b: np.ndarray) -> int:
        return int((np.abs(a[body] - b[body]).sum(axis=2) > 30).sum())

    # a GIF frame has its own palette: a few pixels change in any case
    assert changed(moving[0], moving[2]) > 1000
    assert changed(still[0], still[2]) < 50


def _box_world(with_box: bool) -> World:
    box = Obstacle("box", Shape("box", (0.3, 0.3, 0.3), translation(0.6, -0.6, 0.4)), "m")
    return World(obstacles=(box,) if with_box else ())


def test_a_box_obstacle_shows_in_its_colour(arm: acdm.Robot, tmp_path: Path) -> None:
    # a translucent box over white: each pixel behind two of its faces (front and
    # back) has the colour k·c + (1 − k)·white with k = 1 − (1 − alpha)²
    k = 1 - (1 - OBSTACLE_ALPHA) ** 2
    expected = 255 * (k * np.array(OBSTACLE_COLOUR) + (1 - k))
    kw = {"at": [0.0], "size_px": (400, 400)}
    a = _rgb(save_solution_still(arm, T, Q, tmp_path / "a.png", world=_box_world(True), **kw))
    b = _rgb(save_solution_still(arm, T, Q, tmp_path / "b.png", world=_box_world(False),
                                 **kw))

    def box_coloured(image: np.ndarray) -> int:
        return int((np.abs(image - expected).max(axis=2) <= 4).sum())

    assert box_coloured(a) > 200
    assert box_coloured(b) == 0


def test_goal_triads_show_in_red_green_and_blue(arm: acdm.Robot, tmp_path: Path) -> None:
    goal = np.eye(4)
    goal[:3, 3] = arm.fkine(Q[2])[:3, 3] + (0.0, 0.0, 200.0)
    kw = {"at": [2.0], "size_px": (400, 400)}
    a = _rgb(save_solution_still(arm, T, Q, tmp_path / "a.png",
                                 world=World(goals=(("goal 1", goal),)), **kw))
    b = _rgb(save_solution_still(arm, T, Q, tmp_path / "b.png", **kw))
    differ = np.abs(a - b).sum(axis=2) > 60
    red = differ & (a[..., 0] > 180) & (a[..., 1] < 120) & (a[..., 2] < 120)
    assert red.sum() > 5


def test_still_has_its_size_and_text_beside_the_view(arm: acdm.Robot,
                                                     tmp_path: Path) -> None:
    plain = save_solution_still(arm, T, Q, tmp_path / "a.png", size_px=(800, 500))
    told = save_solution_still(arm, T, Q, tmp_path / "b.png", size_px=(800, 500),
                               text=["cycle time 2.000 s", "cost 12.5", "goals met 1 of 1"])
    a, b = _rgb(plain), _rgb(told)
    assert a.shape == (500, 800, 3)
    right = (slice(40, None), slice(540, None))
    assert int((a[right].sum(axis=2) < 300).sum()) == 0        # nothing there
    assert int((b[right].sum(axis=2) < 300).sum()) > 200       # dark text


def test_bad_input_is_a_model_error(arm: acdm.Robot, tmp_path: Path) -> None:
    with pytest.raises(ModelError, match="6 joint values"):
        save_solution_gif(arm, T, Q[:, :5], tmp_path / "m.gif")
    with pytest.raises(ModelError, match="at least 2 frames"):
        save_solution_gif(arm, T, Q, tmp_path / "m.gif", frames=1)
    with pytest.raises(ModelError, match=r"must end in \.gif"):
        save_solution_gif(arm, T, Q, tmp_path / "m.png")
    with pytest.raises(ModelError, match="increase strictly"):
        save_solution_still(arm, np.array([0.0, 1.0, 1.0]), Q, tmp_path / "m.png")
    with pytest.raises(ModelError, match="100×100"):
        save_solution_still(arm, T, Q, tmp_path / "m.png", size_px=(50, 400))
