"""How expressions split around a closed sum."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from acdm.algebra.parser import parse
from acdm.algebra.structure import closed_structure, closes_loops, leg_groups
from acdm.errors import NotSupportedError


def test_prefix_legs_platform_and_tail() -> None:
    s = closed_structure(parse("R1 · L2 · (R3 · D4 + (R5 × R6) · D7) · L8 · (R9 + R10)"))
    assert s is not None
    assert [str(p) for p in s.prefix] == ["R¹", "L²"]
    assert s.leg_names == ("R3", "R5") and s.platform.name == "L8"
    assert len(s.tail) == 2  # the platform and a tree of two arms on it


@pytest.mark.parametrize("text", ["R1 · (R2 + R3)", "R1 · R2", "(R1 + R2)", "R1 × R2"])
def test_open_expressions_close_no_loops(text: str) -> None:
    assert not closes_loops(parse(text)) and closed_structure(parse(text)) is None


@pytest.mark.parametrize(("text", "words"), [
    ("(R1 + R2) · L3 · (R4 + R5) · L6", "one closed sum"),
    ("R1 · ((R2 + R3) · L4 + R5)", "inside a branch"),
    ("((R1 + R2) · L3 · R6 + R4) · L5", "one closed sum"),
    ("(R1 · (R2 + R3) + R4) · L5", "contains a sum"),
    ("(R1 + R2) · (R3 + R4)", "directly by the sum"),
])
def test_unsupported_loops(text: str, words: str) -> None:
    with pytest.raises(NotSupportedError, match=words):
        closed_structure(parse(text))


def test_leg_groups_follow_the_crosses() -> None:
    assert leg_groups(parse("R1 · L2 · (R3 × R4) · D5")) == (("R1",), ("L2",), ("R3", "R4"),
                                                                ("D5",))


@given(st.integers(min_value=2, max_value=6), st.integers(min_value=0, max_value=3))
def test_any_number_of_legs_and_prefix_modules(k: int, prefix: int) -> None:
    n = 100
    pre = [f"R{n + i}" for i in range(prefix)]
    legs = [f"R{2 * i + 1} · D{2 * i + 2}" for i in range(k)]
    text = " · ".join([*pre, "(" + " + ".join(legs) + ")", "L99"])
    s = closed_structure(parse(text))
    assert s is not None and len(s.legs) == k and len(s.prefix) == prefix
    assert s.platform.name == "L99"
