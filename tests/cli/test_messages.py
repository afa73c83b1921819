"""Messages a newcomer meets first: mistyped options, missing files, IK advice, help
texts and ``dir(acdm)``, each in the user's words rather than the code's."""

from __future__ import annotations

import acdm
from tests.cli.conftest import run_cli

PAPER = "examples/paper-6dof.yaml"


def test_a_mistyped_option_is_named_before_a_missing_required_one() -> None:
    result = run_cli("fk", PAPER, "--joints", "0 0 0 0 0 0")
    assert result.code == 2
    assert "unrecognized arguments: --joints" in result.err
    assert "did you mean --q?" in result.err and "required" not in result.err


def test_a_close_misspelling_gets_the_option_it_resembles() -> None:
    result = run_cli("ik", PAPER, "--xyz", "400", "0", "800", "--restrats", "5")
    assert result.code == 2 and "did you mean --restarts?" in result.err


def test_negative_values_are_values_not_unknown_options() -> None:
    result = run_cli("fk", PAPER, "--q", "-0.5 0 0 0 0 0")
    assert result.code == 0, result.err
    result = run_cli("fk", PAPER)  # nothing mistyped: argparse's own message
    assert result.code == 2 and "required: --q" in result.err


def test_a_missing_file_is_said_without_a_key_path() -> None:
    result = run_cli("check", "nonexist.yaml")
    assert result.code == 2
    assert "nonexist.yaml: file not found" in result.err and "<root>" not in result.err


def test_ik_advice_names_the_options() -> None:
    # 1 iteration, no restarts: the target (reachable) is not found, and the advice is
    # in option names
    result = run_cli("ik", PAPER, "--xyz", "400", "0", "800", "--restarts", "0",
                     "--max-iterations", "1", "--q0", "0 0 0 0 0 0")
    assert result.code == 1, result.out + result.err
    assert "--restarts (0 now)" in result.out and "--q0" in result.out
    assert "restarts=" not in result.out


def test_help_says_what_the_defaults_are() -> None:
    ik_help = run_cli("ik", "-h").out
    q0 = ik_help.split("--q0 VALUES", 2)[2].split("--seed", 1)[0]
    assert "table of 256 starts" in " ".join(q0.split())
    assert "default: random" not in ik_help
    assert "URDF" in run_cli("fk", "-h").out


def test_dir_shows_the_api_only() -> None:
    names = dir(acdm)
    assert names == sorted(acdm.__all__)
    assert not {"Any", "os", "Mapping", "Sequence", "TYPE_CHECKING"} & set(names)
