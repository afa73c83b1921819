"""The commands that take a catalog file also take a shipped set's portable name
(``--catalog acdm:improv``), and refuse an unknown one with the valid names."""

from __future__ import annotations

from pathlib import Path

from acdm.catalog.portable import shipped_sets
from acdm.cli.serve_cmd import initial_state
from tests.cli.conftest import run_cli

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def test_catalog_takes_a_portable_name() -> None:
    r = run_cli("catalog", "--catalog", "acdm:improv", "--show", "PB21")
    assert r.code == 0, r.err
    assert "PB21: kind N, 2 joint(s)" in r.out
    assert str(shipped_sets()["acdm:improv"]) in r.out  # where it came from


def test_catalog_refuses_an_unknown_portable_name() -> None:
    r = run_cli("catalog", "--catalog", "acdm:nope")
    assert r.code != 0 and "Traceback" not in r.err
    assert "--catalog: 'acdm:nope' is not a module set that ships with acdm" in r.err
    assert "acdm:geometric-primitives, acdm:improv" in r.err


def test_serve_takes_portable_names_in_the_file_and_the_option() -> None:
    robot, files = initial_state(str(EXAMPLES / "improv-6dof.yaml"),
                                 ["acdm:geometric-primitives"])
    assert "catalogs" not in robot  # the server holds them
    assert files == [shipped_sets()["acdm:improv"], shipped_sets()["acdm:geometric-primitives"]]
