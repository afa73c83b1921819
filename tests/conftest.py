"""Shared test settings.

Robot files: the command line's cache of checked robot files (acdm.io.robot_cache) goes
to a folder of this run's own, so the suite neither reads nor fills the user's cache.

Hypothesis: no per-example deadline and no "too slow" health check. CI machines are
shared and small (2 cores); a property must hold, however long one example takes on a
loaded machine. Speed is measured in benchmarks/, never by timed unit tests.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "acdm", deadline=None, suppress_health_check=[HealthCheck.too_slow],
    print_blob=True)
settings.load_profile("acdm")


def pytest_configure(config: pytest.Config) -> None:
    """Put the robot cache in a folder of this run's (inherited by xdist's workers and
    by every command a test runs, removed at the end), and compile the kernels before
    the tests start (in the main process, before xdist starts its workers), so that a
    command a test runs in a subprocess finds them and prints no first-run notice
    (tests/cli/test_cold_start.py checks the notice, with an empty cache of its own)."""
    if "ACDM_CACHE_DIR" not in os.environ:
        folder = tempfile.mkdtemp(prefix="acdm-robot-cache-")
        os.environ["ACDM_CACHE_DIR"] = folder
        atexit.register(shutil.rmtree, folder, ignore_errors=True)
    if hasattr(config, "workerinput"):
        return
    from acdm.cli.kernel_notice import compile_all

    compile_all(sys.stderr)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    """No process a test started outlives the suite (:mod:`tests.processes`)."""
    from tests.processes import stop_all

    stop_all()
