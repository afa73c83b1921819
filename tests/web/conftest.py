"""Fixtures of the web configurator's tests: the app in-process and a live server."""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import pytest

pytest.importorskip("fastapi", reason="the web extra (fastapi, uvicorn) is not installed")

import uvicorn
import yaml
from starlette.testclient import TestClient

from acdm.cli.serve_cmd import initial_state, listening_socket
from acdm.web.api import Limits, WebConfig, warm_up
from acdm.web.connections import server_config
from acdm.web.examples import example_catalogs
from acdm.web.server import create_app

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
PAPER = EXAMPLES / "paper-6dof.yaml"
#: The browser of the page's tests (Debian's Chromium; ``ACDM_CHROMIUM`` to change it).
CHROMIUM = os.environ.get("ACDM_CHROMIUM", "/usr/bin/chromium")
#: Flags of every launch: no network of its own.
_COMMON = ["--no-sandbox", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync",
           "--enable-unsafe-swiftshader"]
#: Its flags: headless WebGL on SwiftShader (through ANGLE) in Chromium's GPU process,
#: which composites too. With ``--disable-gpu`` (:data:`SOFTWARE_FLAGS`) the compositing
#: is software and the main thread reads every canvas frame back (ReadPixels waiting for
#: SwiftShader): a slider move's page wait 100-200 ms instead of 11-17 ms (issue #28,
#: ``benchmarks/redraw_bench.py``).
FLAGS = [*_COMMON, "--use-angle=swiftshader", "--use-gl=angle", "--ignore-gpu-blocklist"]
#: Software compositing, WebGL on SwiftShader in the renderer: the flags of the page's
#: functional tests, which draw no faster than they check (35-45 % less CPU than
#: :data:`FLAGS` for the same tests: 57-62 s against 88-103 s for six of
#: ``test_v3_page.py``'s, at load 6-7). A module that measures the redraw sets
#: ``BROWSER_FLAGS = FLAGS`` (``test_redraw.py``).
SOFTWARE_FLAGS = [*_COMMON, "--disable-gpu", "--use-gl=swiftshader"]


def zip_member(content: bytes, suffix: str) -> str:
    """The text of the one member of a zip whose name ends with ``suffix``."""
    import io
    import zipfile

    with zipfile.ZipFile(io.BytesIO(content)) as archive:
        (name,) = [n for n in archive.namelist() if n.endswith(suffix)]
        return archive.read(name).decode("utf-8")


def paper_mapping() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(PAPER.read_text(encoding="utf-8"))
    return data


@pytest.fixture(scope="session")
def warmed() -> None:
    """The compiled FK/IK kernels are built once (a minute with a cold numba cache)."""
    warm_up()


def local_client(app: Any) -> TestClient:
    """A test client whose requests name this machine (``Host: 127.0.0.1``), as a
    browser on it does; the server refuses other host names."""
    return TestClient(app, base_url="http://127.0.0.1")


@pytest.fixture(scope="session")
def client(warmed: None) -> Iterator[TestClient]:
    robot, catalogs = initial_state(str(PAPER), [str(EXAMPLES / "catalog-user.yaml")])
    app = create_app(WebConfig(catalogs=tuple(catalogs), initial=robot,
                               limits=Limits(seconds=60.0), examples=EXAMPLES,
                               known_catalogs=example_catalogs(EXAMPLES)))
    with local_client(app) as c:
        yield c


@contextmanager
def serving(file: Path, limits: Limits | None = None) -> Iterator[str]:
    """A real uvicorn server of ``file`` on 127.0.0.1 and a free port, stopped at the end."""
    robot, catalogs = initial_state(str(file), [])
    lim = limits or Limits(seconds=60.0)
    app = create_app(WebConfig(catalogs=tuple(catalogs), initial=robot, limits=lim,
                               examples=EXAMPLES, known_catalogs=example_catalogs(EXAMPLES)))
    sock = listening_socket("127.0.0.1", 0)  # as acdm serve binds its socket
    port = sock.getsockname()[1]
    server = uvicorn.Server(server_config(app, lim, log_level="warning"))
    thread = threading.Thread(target=server.run, kwargs={"sockets": [sock]}, daemon=True)
    thread.start()
    deadline = time.monotonic() + 30
    while not server.started:
        assert thread.is_alive() and time.monotonic() < deadline, "the server did not start"
        time.sleep(0.05)
    try:
        yield f"http://127.0.0.1:{port}"
    finally:
        server.should_exit = True
        thread.join(timeout=10)
        sock.close()


@pytest.fixture(scope="session")
def live_server(warmed: None) -> Iterator[str]:
    """The page of the paper's robot on a live server."""
    with serving(PAPER) as url:
        yield url


@pytest.fixture(scope="module")
def browser(request: pytest.FixtureRequest) -> Iterator[Any]:
    """One headless Chromium for a module's tests, without a network of its own; skipped
    with the reason when Chromium or the playwright package is missing (.ci/run installs
    both). A module's live server must start after it (a ``server`` fixture that takes
    ``browser``): the server's worker processes are forked from this process and hold the
    pipe to Playwright's driver, which would not exit while they live."""
    if not (os.path.isfile(CHROMIUM) and os.access(CHROMIUM, os.X_OK)):
        pytest.skip(f"no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does)")
    sync_api = pytest.importorskip("playwright.sync_api",
                                   reason="the playwright package is not installed")
    with sync_api.sync_playwright() as p:
        flags = getattr(request.module, "BROWSER_FLAGS", SOFTWARE_FLAGS)
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=flags,
                              timeout=60_000)
        try:
            yield b
        finally:
            b.close()


@pytest.fixture(scope="module")
def server(browser: Any, warmed: None) -> Iterator[str]:
    """The page of the paper's robot on a live server, one per test module: started after
    the module's browser and stopped before it closes (see :func:`browser`). A module
    may define its own (``test_e2e.py``'s raises the caps)."""
    with serving(PAPER) as url:
        yield url


@pytest.fixture(params=["desktop", "phone"])
def page(request: pytest.FixtureRequest, browser: Any, server: str) -> Iterator[Any]:
    """A fresh page of ``server`` at 1280×800 (``desktop``) and at 390×844 (``phone``):
    the ``Page`` of :mod:`tests.web.test_e2e`, closed at the end."""
    from tests.web.test_e2e import Page  # (it imports this module)

    p = Page(browser, server, request.param)
    try:
        yield p
    finally:
        p.close()
