"""The code stays ruff- and mypy-clean: run both, as CI does, from the test suite."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _run(*cmd: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600, check=False)


def test_ruff_clean() -> None:
    ruff = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))
    result = _run(ruff, "check", "src", "tests", "benchmarks", "tools")
    assert result.returncode == 0, result.stdout + result.stderr


@pytest.mark.skipif(sys.platform == "win32", reason="CI runs on Linux")
def test_mypy_clean() -> None:
    result = _run(sys.executable, "-m", "mypy")
    assert result.returncode == 0, result.stdout + result.stderr


def _pins() -> dict[str, str]:
    """``constraints.txt`` as {normalised name: version}."""
    pins: dict[str, str] = {}
    for line in (ROOT / "constraints.txt").read_text(encoding="utf-8").splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            name, _, version = line.partition("==")
            assert version, f"constraints.txt: {line!r} is not pinned with =="
            pins[_normalised(name)] = version.strip()
    return pins


def _normalised(name: str) -> str:
    return name.strip().lower().replace("_", "-").replace(".", "-")


def test_the_test_environment_is_pinned() -> None:
    """Every package of the test extra is pinned in constraints.txt, which the README's
    test command and .ci/run install with, and the tools that judge the code run at
    their pinned versions (a fresh venv without ``-c constraints.txt`` fails here, not
    later with another mypy's verdict)."""
    import re
    import tomllib
    from importlib.metadata import version

    pins = _pins()
    extra = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))[
        "project"]["optional-dependencies"]["test"]
    names = {_normalised(re.split(r"[\[<>=!~ ;]", req, maxsplit=1)[0]) for req in extra}
    assert not names - pins.keys(), f"not pinned in constraints.txt: {names - pins.keys()}"
    for tool in ("mypy", "ruff", "pytest", "hypothesis", "numpy"):
        assert version(tool) == pins[tool], (
            f"{tool} {version(tool)} is installed, constraints.txt pins {pins[tool]}: "
            "install with pip install -c constraints.txt -e '.[test]'")
