"""``acdm animate TASK --solution S.json``: the GIF and the still of a CoBRA solution
are written with the frames and size asked for, the robot moves, the obstacles show,
and bad input is one error line with exit code 2."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from PIL import Image

from acdm.viz.world_scene import OBSTACLE_ALPHA, OBSTACLE_COLOUR
from tests.cli.conftest import run_cli
from tests.sets import IMPROV

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "cobra"
PTP3 = str(DATA / "simple" / "PTP_3.json")
PTP3_VALID = str(DATA / "solutions" / "ptp3_valid.json")
OBSTACLE = DATA / "acdm" / "obstacle.json"
OBSTACLE_VALID = str(DATA / "solutions" / "obstacle_valid.json")


def _rgb(path: Path, frame: int = 0) -> np.ndarray:
    with Image.open(path) as im:
        im.seek(frame)
        return np.asarray(im.convert("RGB"), dtype=np.int16)


def test_ptp3_gif_has_the_frames_and_size_and_the_robot_moves(tmp_path: Path) -> None:
    gif = tmp_path / "solution.gif"
    run = run_cli("animate", PTP3, "--solution", PTP3_VALID, "--modules", str(IMPROV),
                  "-o", str(gif), "--frames", "6", "--size", "320x240", "--format", "json")
    assert run.code == 0, run.err
    data = json.loads(run.out)
    assert data["gif"] == str(gif) and data["still"] is None and data["frames"] == 6
    assert data["valid"] is True and (data["goals_met"], data["goals"]) == (3, 3)
    assert data["duration_s"] == pytest.approx(7.9)
    assert data["cost"] == pytest.approx(139.01756776874535, rel=1e-9)
    with Image.open(gif) as im:
        assert im.n_frames == 6 and im.size == (320, 240)
    first, last = _rgb(gif, 0)[50:], _rgb(gif, 5)[50:]   # below the title
    assert int((np.abs(first - last).sum(axis=2) > 30).sum()) > 1000


def test_ptp3_still_has_its_size_and_the_numbers_in_text(tmp_path: Path) -> None:
    png = tmp_path / "still.png"
    run = run_cli("animate", PTP3, "--solution", PTP3_VALID, "--still", str(png))
    assert run.code == 0, run.err
    assert run.out.startswith(f"wrote {png}: task 'simple/PTP_3'")
    assert "solution valid, cost 139.018, goals met 3 of 3" in run.out
    image = _rgb(png)
    assert image.shape == (620, 1000, 3)
    beside = image[60:, 670:]  # the text column holds dark glyphs
    assert int((beside.sum(axis=2) < 300).sum()) > 500


def test_an_invalid_solution_is_drawn_and_said(tmp_path: Path) -> None:
    png = tmp_path / "hit.png"
    run = run_cli("animate", PTP3, "--solution", str(DATA / "solutions" /
                                                      "ptp3_machine_hit.json"),
                  "--still", str(png), "--format", "json")
    assert run.code == 0, run.err
    assert json.loads(run.out)["valid"] is False and png.is_file()


def _obstacle_colour_pixels(image: np.ndarray) -> int:
    k = 1 - (1 - OBSTACLE_ALPHA) ** 2   # behind two faces of a translucent solid
    expected = 255 * (k * np.array(OBSTACLE_COLOUR) + (1 - k))
    return int((np.abs(image - expected).max(axis=2) <= 4).sum())


def test_the_tasks_obstacles_show(tmp_path: Path) -> None:
    bare = tmp_path / "bare.json"
    task = json.loads(OBSTACLE.read_text())
    task["obstacles"] = []
    bare.write_text(json.dumps(task))
    pictures = {}
    for name, path in (("with", str(OBSTACLE)), ("without", str(bare))):
        png = tmp_path / f"{name}.png"
        run = run_cli("animate", path, "--solution", OBSTACLE_VALID, "--still", str(png))
        assert run.code == 0, run.err
        pictures[name] = _rgb(png)
    assert _obstacle_colour_pixels(pictures["with"]) > 500
    assert _obstacle_colour_pixels(pictures["without"]) == 0


def _edited(tmp_path: Path, edit: Any) -> str:
    data = json.loads(Path(PTP3_VALID).read_text())
    edit(data)
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(data))
    return str(path)


def _drop_a_joint(data: dict[str, Any]) -> None:
    for key in ("q", "dq", "ddq"):
        data["trajectory"][key] = [row[:-1] for row in data["trajectory"][key]]


def _unknown_module(data: dict[str, Any]) -> None:
    data["moduleOrder"][3] = "999"


@pytest.mark.parametrize(("edit", "message"), [
    (_drop_a_joint, "the trajectory has 5 joint values per step, the robot 6 joints"),
    (_unknown_module, "module '999' is not in the module set"),
])
def test_a_solution_that_does_not_fit_is_one_error_line(tmp_path: Path, edit: Any,
                                                        message: str) -> None:
    solution = _edited(tmp_path, edit)
    gif = tmp_path / "m.gif"
    run = run_cli("animate", PTP3, "--solution", solution, "-o", str(gif))
    assert run.code == 2
    assert run.err.count("\n") == 1 and run.err.startswith("acdm: error: TaskFileError: ")
    assert message in run.err and solution in run.err and "Traceback" not in run.err
    assert not gif.exists()


@pytest.mark.parametrize(("extra", "message"), [
    (["--solution", OBSTACLE_VALID, "-o", "m.gif"], "is for task 'acdm/obstacle', not "
     "'simple/PTP_3'"),
    (["--solution", PTP3_VALID, "--path", "0 0 0 0 0 0; 1 0 0 0 0 0", "-o", "m.gif"],
     "--path and --solution exclude each other"),
    (["--solution", PTP3_VALID], "needs -o FILE.gif and/or --still"),
    (["--solution", PTP3_VALID, "--still", "m.gif"], "must end in .png or .svg or .pdf"),
    (["--solution", PTP3_VALID, "-o", "m.gif", "--still", "m.txt"], "--still 'm.txt' must"),
    (["--solution", PTP3_VALID, "-o", "m.png"], "-o 'm.png' must end in .gif"),
    (["--solution", PTP3_VALID, "-o", "m.gif", "--frames", "1"], "at least 2"),
    (["--still", "m.png", "--path", "0 0 0 0 0 0; 1 0 0 0 0 0", "-o", "m.gif"],
     "--still goes with --solution"),
    (["--solution", PTP3_VALID, "-o", "m.gif", "--size", "big"], "WIDTHxHEIGHT"),
    (["-o", "m.gif"], "needs --path WAYPOINTS and -o FILE.gif (or --solution"),
])
def test_bad_options_exit_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                            extra: list[str], message: str) -> None:
    monkeypatch.chdir(tmp_path)
    run = run_cli("animate", PTP3, *extra)
    assert run.code == 2 and message in run.err and "Traceback" not in run.err
    assert not list(tmp_path.iterdir())  # nothing written
