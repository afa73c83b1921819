"""``acdm simulate``: files written and readable, summary, exit codes 0 / 1 / 2."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from PIL import Image

from tests.cli.conftest import EXAMPLES, run_cli

SCARA = str(EXAMPLES / "scara-4dof.yaml")
PAPER = str(EXAMPLES / "paper-6dof.yaml")


def _check_files(out: Path, samples: int, frames: int) -> None:
    with (out / "trajectory.csv").open(encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    assert len(rows) == samples + 1
    assert rows[0][0] == "t [s]" and rows[0][-1] == "qz"
    assert all(len(r) == len(rows[0]) for r in rows)
    float(rows[-1][0])
    png = (out / "joints.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    with Image.open(out / "motion.gif") as gif:
        assert gif.format == "GIF" and gif.n_frames == min(frames, samples)


def test_joint_motion_ok(tmp_path: Path) -> None:
    out = tmp_path / "run"
    result = run_cli("simulate", SCARA, "--from", "0 0 20 0", "--to", "0.5 -0.4 60 1",
                     "--rate", "40", "--payload", "1kg", "-o", str(out), "--frames", "3",
                     "--format", "json")
    assert result.code == 0, result.err
    data = json.loads(result.out)
    assert data["verdict"] == "ok" and data["first_failure"] is None
    assert [j["name"] for j in data["joints"]] == ["R1", "R2", "D3", "R4"]
    # the slowest joint at its limit, up to where the samples fall around the peak at T/2
    peak = max(j["peak_speed_ratio"] for j in data["joints"])
    assert 1 - 2 / (data["samples"] - 1) ** 2 <= peak <= 1 + 1e-12
    _check_files(out, data["samples"], 3)


def test_too_fast_exit_1_with_first_failure(tmp_path: Path) -> None:
    result = run_cli("simulate", SCARA, "--from", "0 0 20 0", "--to", "1.5 -1.4 140 1",
                     "--duration", "0.3", "--profile", "trapezoidal", "--rate", "30",
                     "-o", str(tmp_path), "--frames", "2")
    assert result.code == 1, result.err
    assert "verdict: FAIL at sample" in result.out and "speed" in result.out
    assert "wrote" in result.out and (tmp_path / "motion.gif").exists()


def test_cartesian_line(tmp_path: Path) -> None:
    result = run_cli("simulate", PAPER, "--from", "0 0.3 0.4 0 0.5 0",
                     "--to", "0.3 0.5 0.3 0.1 0.3 0.2", "--cartesian", "--rate", "20",
                     "--payload", "2 kg", "-o", str(tmp_path), "--frames", "2", "--no-progress")
    assert result.code in (0, 1), result.err
    assert "Cartesian (straight tool line)" in result.out
    with (tmp_path / "trajectory.csv").open(encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    first, last = rows[0], rows[-1]
    start = [float(first[f"{c} [mm]"]) for c in "xyz"]
    end = [float(last[f"{c} [mm]"]) for c in "xyz"]
    mid = rows[len(rows) // 2]
    middle = [float(mid[f"{c} [mm]"]) for c in "xyz"]
    # the middle sample lies on the segment start-end
    import numpy as np

    a, b, m = np.array(start), np.array(end), np.array(middle)
    u = (b - a) / np.linalg.norm(b - a)
    assert np.linalg.norm((m - a) - ((m - a) @ u) * u) < 1e-4


def test_cartesian_failure_reported(tmp_path: Path) -> None:
    result = run_cli("simulate", PAPER, "--from", "0 0.3 0.4 0 0.5 0",
                     "--to", "pose: 3000 0 800 0 0 0", "--cartesian", "--duration", "1",
                     "--rate", "10", "-o", str(tmp_path), "--frames", "2", "--format", "json")
    assert result.code == 1, result.err
    data = json.loads(result.out)
    assert data["cartesian"]["solved"] is False and data["cartesian"]["failed_at"] > 0
    assert data["verdict"] == "fail"


@pytest.mark.parametrize("argv", [
    ("--from", "0 0 0", "--to", "0 0 0 0"),
    ("--from", "0 0 0 0", "--to", "0 0 0 0", "--rate", "-5"),
    ("--from", "0 0 0 0", "--to", "1 0 0 0", "--payload", "heavy"),
    ("--from", "0 0 0 0", "--to", "1 0 0 0", "--frames", "500"),
    ("--from", "0 0 0 0", "--to", "pose: 1 2 3 0 0 0"),          # a pose needs --cartesian
    ("--from", "0 0 0 0", "--to", "pose: 1 2 3", "--cartesian"),  # 6 numbers
    ("--from", "0 0 0 0", "--to", "1 0 0 0", "--profile", "cubic"),
])
def test_bad_input_exit_2(tmp_path: Path, argv: tuple[str, ...]) -> None:
    result = run_cli("simulate", SCARA, *argv, "-o", str(tmp_path / "x"))
    assert result.code == 2, (argv, result.out, result.err)
    assert "Traceback" not in result.err
    assert not (tmp_path / "x" / "motion.gif").exists()
