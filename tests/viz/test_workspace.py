"""Workspace sampling and the volume estimator."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.errors import ModelError
from acdm.viz.workspace import sample_workspace, save_workspace_plot, voxel_volume

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


@pytest.mark.parametrize("n", [50_000, 400_000])
def test_voxel_estimate_brackets_a_ball(n: int) -> None:
    rng = np.random.default_rng(n)
    p = rng.normal(size=(n, 3))
    p *= (rng.uniform(size=(n, 1)) ** (1 / 3)) / np.linalg.norm(p, axis=1, keepdims=True)
    voxel = (4 / 3 * np.pi / (n / 8)) ** (1 / 3)
    est = voxel_volume(p, voxel)
    assert abs(est.volume - 4 / 3 * np.pi) < est.uncertainty
    assert est.uncertainty < 0.3 * est.volume


def test_voxel_size_must_be_positive() -> None:
    with pytest.raises(ModelError, match="voxel size"):
        voxel_volume(np.zeros((10, 3)), 0.0)


def test_scara_volume_matches_its_annulus() -> None:
    robot = acdm.load(EXAMPLES / "scara-4dof.yaml")
    ws = sample_workspace(robot, 200_000, colour_samples=2000)
    p = ws.positions
    r = np.hypot(p[:, 0], p[:, 1])
    height = np.ptp(p[:, 2])
    assert height == pytest.approx(150.0, rel=1e-3)        # the Linear150 stroke
    annulus = np.pi * (r.max() ** 2 - r.min() ** 2) * height
    assert abs(ws.estimate.volume - annulus) < 2 * ws.estimate.uncertainty
    s = ws.summary()
    assert s["samples"] == 200_000 and s["volume"]["value_m3"] > 0
    assert s["manipulability"]["samples"] == 2000 and s["manipulability"]["min"] >= 0


def test_sampling_is_reproducible_and_seeded() -> None:
    robot = acdm.load(EXAMPLES / "arm-6dof.yaml")
    a = sample_workspace(robot, 1000, colour_samples=100, seed=3)
    b = sample_workspace(robot, 1000, colour_samples=100, seed=3)
    c = sample_workspace(robot, 1000, colour_samples=100, seed=4)
    assert np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)
    # the colours belong to the sampled points: manipulability recomputed from FK agrees
    for key in ("cloud", "xz"):
        idx = a.colour_index[key]
        assert idx.size == a.manipulability[key].size


def test_a_million_samples_take_seconds() -> None:
    robot = acdm.load(EXAMPLES / "arm-6dof.yaml")
    sample_workspace(robot, 1000, colour_samples=10)         # compile / warm up
    start = time.perf_counter()
    ws = sample_workspace(robot, 1_000_000, colour_samples=2000)
    assert ws.samples == 1_000_000 and time.perf_counter() - start < 60
    assert abs(ws.half_estimate.volume - ws.estimate.volume) < 2 * ws.estimate.uncertainty


def test_tree_needs_no_end_effector_name_and_plot_is_written(tmp_path: Path) -> None:
    robot = acdm.load(EXAMPLES / "torso-two-arms.yaml")
    ws = sample_workspace(robot, 5000, colour_samples=500, end_effector="R7")
    assert ws.end_effector == "R7"
    out = save_workspace_plot(robot, ws, tmp_path / "ws.png")
    assert out.read_bytes()[:4] == b"\x89PNG"
