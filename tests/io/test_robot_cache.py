"""The cache of checked robot files (acdm.io.robot_cache): true entries only."""

from __future__ import annotations

import json
import os
import pickle
import shutil
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

import acdm.io.robot_file as robot_file
from acdm.errors import RobotFileError
from acdm.io import robot_cache
from acdm.io.robot_cache import cached_description
from tests.sets import IMPROV_DIR

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples"
ROBOT = """name: two
catalogs: [parts.yaml]
expression: "R1 · R2"
modules:
  R1: {type: Hinge}
  R2: {type: Hinge}
"""
CATALOG = """units: {{length: mm}}
modules:
  Hinge:
    kind: R
    envelope: [100, 100, {length}]
    surfaces:
      1: {{xyz: [0, 0, {length}], rpy: [0, 0, 0]}}
    default_surface: 1
    joint: {{range: [-170 deg, 170 deg], max_speed: 90 rpm, rated_torque: 40,
            peak_torque: 80}}
    mass: 2.0
"""


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    folder = tmp_path / "cache"
    monkeypatch.setenv("ACDM_CACHE_DIR", str(folder))
    return folder


@pytest.fixture
def robot(tmp_path: Path) -> Path:
    folder = tmp_path / "robot"
    folder.mkdir()
    (folder / "parts.yaml").write_text(CATALOG.format(length=200))
    (folder / "two.yaml").write_text(ROBOT)
    return folder / "two.yaml"


def _no_reading(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("the robot file was read again")

    monkeypatch.setattr(robot_file, "load_description", refuse)


def test_an_unchanged_file_is_not_read_again(cache: Path, robot: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    fresh = robot_file.load_description(str(robot))
    first = cached_description(str(robot))
    assert first == fresh
    assert len(list(cache.glob("*.pickle"))) == 1
    _no_reading(monkeypatch)
    assert cached_description(str(robot)) == fresh


def test_a_changed_catalog_makes_the_entry_stale(cache: Path, robot: Path) -> None:
    before = cached_description(str(robot))
    (robot.parent / "parts.yaml").write_text(CATALOG.format(length=250))
    after = cached_description(str(robot))
    assert after != before
    assert after == robot_file.load_description(str(robot))
    module_type = after.instances[0].module_type
    assert module_type is not None and float(module_type.surface(1).xyz[2]) == 250


def test_a_missing_catalog_is_the_readers_error_not_a_stale_entry(cache: Path,
                                                                  robot: Path) -> None:
    cached_description(str(robot))
    (robot.parent / "parts.yaml").unlink()
    with pytest.raises(RobotFileError, match=r"parts\.yaml"):
        cached_description(str(robot))


def test_a_changed_robot_file_is_another_entry(cache: Path, robot: Path) -> None:
    cached_description(str(robot))
    robot.write_text(ROBOT.replace("R1 · R2", "R2 · R1"))
    assert [t.name for t in cached_description(str(robot)).expression.terms()] == ["R2", "R1"]
    assert len(list(cache.glob("*.pickle"))) == 2


def test_errors_are_never_kept(cache: Path, robot: Path) -> None:
    robot.write_text(ROBOT.replace("Hinge}", "Hnge}", 1))
    for _ in range(2):
        with pytest.raises(RobotFileError, match="Hnge"):
            cached_description(str(robot))
    assert not list(cache.glob("*.pickle"))


def test_off_writes_nothing(tmp_path: Path, robot: Path,
                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ACDM_CACHE_DIR", "off")
    assert robot_cache.cache_dir() is None
    assert cached_description(str(robot)) == robot_file.load_description(str(robot))
    assert not list(tmp_path.rglob("*.pickle"))


def test_an_entry_naming_a_function_is_never_run(cache: Path, robot: Path,
                                                 tmp_path: Path) -> None:
    cached_description(str(robot))
    (entry,) = cache.glob("*.pickle")
    witness = tmp_path / "ran"

    class Payload:
        def __reduce__(self) -> tuple[object, tuple[str]]:
            return (os.mkdir, (str(witness),))

    entry.write_bytes(pickle.dumps(Payload()))
    assert cached_description(str(robot)) == robot_file.load_description(str(robot))
    assert not witness.exists()
    assert pickle.loads(entry.read_bytes()).format == robot_cache.FORMAT  # rewritten


def test_a_folder_others_may_write_is_not_read(cache: Path, robot: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    cached_description(str(robot))
    cache.chmod(0o777)
    calls = []
    real = robot_file.load_description
    monkeypatch.setattr(robot_file, "load_description",
                        lambda *a, **k: calls.append(1) or real(*a, **k))
    cached_description(str(robot))
    assert calls == [1]


_WARNINGS_SCENARIO = """
import json, sys, warnings
import acdm.io.robot_file as robot_file
from acdm.errors import ModuleDataWarning, RobotFileError
from acdm.io.robot_cache import cached_description

def warned():
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        cached_description(sys.argv[1])
    return [w.category.__name__ for w in said if "triangle inequality" in str(w.message)]

out = {"first": warned(), "second": warned()}
real = robot_file.load_description
robot_file.load_description = lambda *a, **k: sys.exit("the robot file was read again")
out["kept"] = warned()
robot_file.load_description = real
with warnings.catch_warnings():
    warnings.simplefilter("error", ModuleDataWarning)
    try:
        cached_description(sys.argv[1])
        out["strict"] = "accepted"
    except RobotFileError as exc:
        out["strict"] = exc.message
print(json.dumps(out))
"""


def test_warnings_are_given_on_every_use_and_strict_still_refuses(cache: Path,
                                                                  tmp_path: Path) -> None:
    # IMPROV's L5 has a non-physical inertia: used as given with a warning. Run in a
    # process of its own, as the command line uses the cache: the default warning
    # filters, whatever earlier tests of a worker (and their threads) left behind.
    folder = tmp_path / "improv"
    shutil.copytree(IMPROV_DIR, folder / "modules" / "improv")
    path = folder / "arm.yaml"
    path.write_text('name: x\ncatalogs: [modules/improv/modules.json]\n'
                    'expression: "L1 · L2"\nmodules:\n  L1: {type: base}\n  L2: {type: L5}\n')
    env = {**os.environ, "ACDM_CACHE_DIR": str(cache), "PYTHONPATH": str(ROOT / "src")}
    run = subprocess.run([sys.executable, "-c", _WARNINGS_SCENARIO, str(path)], env=env,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr[-2000:]
    out = json.loads(run.stdout)
    assert out["first"] == out["second"] == out["kept"] == ["ModuleDataWarning"]
    assert "L5" in out["strict"] and "triangle inequality" in out["strict"]


@pytest.mark.parametrize("name", sorted(p.name for p in EXAMPLES.glob("*.yaml")
                                        if "expression:" in p.read_text()))
def test_every_example_robot_comes_back_equal(name: str, cache: Path,
                                              monkeypatch: pytest.MonkeyPatch) -> None:
    path = str(EXAMPLES / name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fresh = robot_file.load_description(path)
        cached_description(path)
        _no_reading(monkeypatch)
        assert cached_description(path) == fresh


def test_a_command_on_a_kept_file_imports_no_file_reader(tmp_path: Path, robot: Path) -> None:
    # The point of the cache: the second ``acdm fk`` needs neither pydantic (the schemas)
    # nor lark (the grammar) nor yaml. PYTHONPROFILEIMPORTTIME lists every module loaded.
    env = {**os.environ, "ACDM_CACHE_DIR": str(tmp_path / "c"), "PYTHONPROFILEIMPORTTIME": "1",
           "PYTHONPATH": str(ROOT / "src")}
    command = [sys.executable, "-c", "from acdm.cli.main import entry; entry()",
               "fk", str(robot), "--q", "0 0.5"]
    runs = [subprocess.run(command, env=env, capture_output=True, text=True, check=True,
                           timeout=120) for _ in range(2)]
    assert runs[0].stdout == runs[1].stdout and "tool pose" in runs[1].stdout
    loaded = {line.split("|")[-1].strip() for line in runs[1].stderr.splitlines()
              if line.startswith("import time:")}
    assert "acdm.robots.serial" in loaded
    assert not {"pydantic", "lark", "yaml", "scipy", "numba"} & loaded
    first = {line.split("|")[-1].strip() for line in runs[0].stderr.splitlines()
             if line.startswith("import time:")}
    assert {"pydantic", "lark"} <= first


def test_other_libraries_warnings_follow_the_callers_filters(
        cache: Path, robot: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = robot_file.load_description

    def deprecated(*args: object, **kwargs: object) -> object:
        warnings.warn("an old API", DeprecationWarning, stacklevel=1)
        return real(*args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(robot_file, "load_description", deprecated)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("ignore", DeprecationWarning)
        cached_description(str(robot))
    assert not said and len(list(cache.glob("*.pickle"))) == 1  # hidden, and kept
    robot.write_text(ROBOT.replace("R1 · R2", "R2 · R1"))
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always", DeprecationWarning)
        cached_description(str(robot))
    assert [str(w.message) for w in said] == ["an old API"]  # shown when it happens
    assert len(list(cache.glob("*.pickle"))) == 2  # kept, without the library's warning
    _no_reading(monkeypatch)
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        cached_description(str(robot))
    assert not said
