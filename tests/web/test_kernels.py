"""The server's kernels: numpy until the background compile is done, then compiled;
a job that needs no kernels never loads numba; the status the page shows."""

from __future__ import annotations

import pytest

from acdm.kinematics.kernels import backend
from acdm.robots.serial import Robot
from acdm.web import kernels


@pytest.fixture(autouse=True)
def _restore() -> object:
    saved = list(backend.ACTIVE)
    yield None
    backend.ACTIVE[:] = saved


def test_numpy_until_compiled(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ACDM_KERNELS", raising=False)
    monkeypatch.setattr(kernels, "_compiled", lambda: False)
    assert kernels.choose() == "numpy" and backend.active().name == "numpy"
    assert not kernels.collisions_ready()
    monkeypatch.setattr(kernels, "_compiled", lambda: True)
    assert kernels.choose() == "numba"
    assert not backend.ACTIVE  # loaded by the next kinematic call, not by choose()
    assert kernels.collisions_ready()


def test_a_forced_choice_is_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ACDM_KERNELS", "numpy")
    monkeypatch.setattr(kernels, "_compiled", lambda: True)
    backend.select("numpy")
    assert kernels.choose() == "numpy" and not kernels.collisions_ready()
    assert kernels.start_compile() is False  # nothing started behind a forced choice
    assert kernels.status()["state"] == "numpy"


def test_status_counts_the_groups(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ACDM_KERNELS", raising=False)
    s = kernels.status()
    assert s["total"] == len(kernels.groups()) == 3 and 0 <= s["done"] <= 3
    assert s["state"] in ("ready", "compiling", "numpy")


def test_loading_waits_for_the_compile(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ACDM_KERNELS", raising=False)
    monkeypatch.setattr(kernels, "_compiled", lambda: False)
    loaded: list[str] = []
    monkeypatch.setattr(kernels.warm, "load", lambda group, err=None: loaded.append(group.name))
    assert kernels.load_compiled() == "numpy" and loaded == []
    monkeypatch.setattr(kernels, "_compiled", lambda: True)
    monkeypatch.setattr(kernels.backend, "active", lambda: None)
    assert kernels.load_compiled() == "numba"
    assert loaded == ["kinematics", "ik", "collision"]


def test_the_load_job_builds_the_first_robots_collision_model(
        monkeypatch: pytest.MonkeyPatch, warmed: None) -> None:
    from acdm.web import jobs
    from acdm.web.api import WebConfig
    from acdm.web.config import any_robot_from
    from tests.web.conftest import paper_mapping

    cfg = WebConfig(initial=paper_mapping())
    monkeypatch.setattr(kernels, "load_compiled", lambda: "numba")
    assert jobs.load_kernels(cfg) == {"kernels": "numba"}
    robot = any_robot_from(cfg.initial, cfg)  # the same robot, cached
    assert isinstance(robot, Robot) and () in robot._collision_models
