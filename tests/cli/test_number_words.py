"""Numbers after an option as separate words (``--xyz 300 200 900``) mean the same as
one quoted value; the robot file after them stays a positional."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from acdm.cli.number_words import NUMBER_OPTIONS, join_number_words
from acdm.io.pose_input import parse_numbers
from tests.cli.conftest import EXAMPLES, run_cli

PAPER = str(EXAMPLES / "paper-6dof.yaml")


def test_ik_with_separate_words_equals_the_quoted_form() -> None:
    quoted = run_cli("ik", PAPER, "--xyz", "300 -200 900", "--rpy", "0 90 0", "--deg",
                     "--format", "json")
    words = run_cli("ik", "--xyz", "300", "-200", "900", "--rpy", "0", "90", "0", "--deg",
                    PAPER, "--format", "json")
    assert quoted.code == 0 and words.code == 0, (quoted.err, words.err)
    a, b = json.loads(quoted.out), json.loads(words.out)
    assert a["success"] and a["q"] == b["q"] and a["target"] == b["target"]


def test_fk_reads_exponents_expressions_and_units_as_words() -> None:
    result = run_cli("fk", PAPER, "--q", "0", "pi/2", "-1e-3", "0", "0", "90deg", "--format",
                     "json")
    assert result.code == 0, result.err
    np.testing.assert_allclose(json.loads(result.out)["q"],
                               [0, np.pi / 2, -1e-3, 0, 0, np.pi / 2], rtol=1e-15)


def test_a_word_that_is_not_a_number_ends_the_list() -> None:
    assert join_number_words(["ik", "--xyz", "1", "2", "robot.yaml", "3"]) == [
        "ik", "--xyz", "1 2", "robot.yaml", "3"]
    result = run_cli("ik", PAPER, "--xyz", "1", "2", "three")
    assert result.code == 2
    assert "three" in result.err  # argparse names the word it did not expect


def test_nothing_after_a_double_dash_is_joined() -> None:
    assert join_number_words(["--q", "1", "--", "--q", "2", "3"]) == ["--q", "1", "--", "--q",
                                                                      "2", "3"]


def test_other_options_and_the_quoted_form_are_left_alone() -> None:
    argv = ["ik", PAPER, "--seed", "3", "--restarts", "4", "--xyz", "0 -111 1394", "--tol",
            "1e-6,1e-6"]
    assert join_number_words(argv) == argv


#: Within the range of numbers acdm reads (magnitudes up to 1e30, acdm.exact.MAX_INPUT).
READABLE = st.floats(min_value=-1e30, max_value=1e30).filter(lambda v: v == 0 or abs(v) > 1e-250)


@given(st.sampled_from(sorted(NUMBER_OPTIONS)), st.lists(READABLE, min_size=1, max_size=16))
def test_joined_words_read_back_as_the_same_numbers(option: str, values: list[float]) -> None:
    words = [repr(v) for v in values]
    out = join_number_words(["cmd", option, *words, "robot.yaml"])
    assert out[:2] == ["cmd", option] and out[-1] == "robot.yaml" and len(out) == 4
    assert parse_numbers(out[2], len(values), option) == values


def test_the_equals_form_joins_too() -> None:
    quoted = run_cli("fk", PAPER, "--q", "0 0.5 1 0 0 0", "--format", "json")
    words = run_cli("fk", PAPER, "--q=0", "0.5", "1", "0", "0", "0", "--format", "json")
    assert quoted.code == 0 and words.code == 0, words.err
    assert json.loads(quoted.out)["q"] == json.loads(words.out)["q"]
    assert join_number_words(["--q=robot.yaml", "1"]) == ["--q=robot.yaml", "1"]
