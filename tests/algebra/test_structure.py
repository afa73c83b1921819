"""How expressions are cut around their closed sums: pieces, ends, legs, platforms."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from acdm.algebra.parser import parse
from acdm.algebra.structure import closes_loops, leg_groups, loop_structure
from acdm.errors import NotSupportedError


def _ends(text: str) -> dict[str, tuple[str | None, str | None]]:
    s = loop_structure(parse(text))
    assert s is not None
    return {e.term: (e.platform, e.branch) for e in s.ends}


def test_prefix_legs_platform_and_a_tree_on_it() -> None:
    s = loop_structure(parse("R1 · L2 · (R3 · D4 + (R5 × R6) · D7) · L8 · (R9 + R10)"))
    assert s is not None and s.main == "L8" and s.platforms == ("L8",)
    (cs,) = s.sums
    assert cs.leg_names == ("R3", "R5") and cs.carrier == "L2" and cs.depth == 0
    assert [str(p.expression) for p in s.pieces] == ["R¹ · L² · (R³ · D⁴ + (R⁵ × R⁶) · D⁷)",
                                                     "L⁸ · (R⁹ + R¹⁰)"]
    assert _ends("R1 · L2 · (R3 · D4 + (R5 × R6) · D7) · L8 · (R9 + R10)") == {
        "D4": ("L8", "R3"), "D7": ("L8", "R5"), "R9": (None, "R9"), "R10": (None, "R10")}


@pytest.mark.parametrize("text", ["R1 · (R2 + R3)", "R1 · R2", "(R1 + R2)", "R1 × R2"])
def test_open_expressions_close_no_loops(text: str) -> None:
    assert not closes_loops(parse(text)) and loop_structure(parse(text)) is None


def test_two_stages_in_series() -> None:
    s = loop_structure(parse("(R1 · D2 + R3 · D4) · L5 · (R6 · D7 + R8 · D9) · L10"))
    assert s is not None and s.platforms == ("L5", "L10") and s.main == "L10"
    assert [c.carrier for c in s.sums] == [None, "L5"]
    assert _ends("(R1 · D2 + R3 · D4) · L5 · (R6 · D7 + R8 · D9) · L10")["D7"] == ("L10", "R6")


def test_a_loop_inside_a_leg() -> None:
    text = "(R1 · L2 · R3 · (R4 · L5 · R6 + R7 · L8 · R9) · L10 · R11 + R12 · L13) · L14"
    s = loop_structure(parse(text))
    assert s is not None and s.main == "L14"
    inner, outer = s.sums
    assert (inner.platform, inner.carrier, inner.depth) == ("L10", "R3", 1)
    assert (outer.platform, outer.leg_names, outer.depth) == ("L14", ("R1", "R12"), 0)
    ends = _ends(text)
    assert ends["R6"] == ("L10", "R4") and ends["R11"] == ("L14", "R1")
    assert ends["L13"] == ("L14", "R12")
    # the inner platform's piece hangs on its first leg's end, before the outer one
    assert [p.root for p in s.pieces] == [None, "L10", "L14"]
    assert s.hang("L10").term == "R6" and s.hang("L14").term == "L13"
    assert s.loop_terms == frozenset(t.name for t in parse(text).terms()) - {"L14"}


def test_a_leg_that_ends_in_a_sum_closes_every_branch() -> None:
    ends = _ends("(R1 · L2 · (R3 · L4 + R5 · L6) + R7 · L8) · L9")
    assert ends == {"L4": ("L9", "R3"), "L6": ("L9", "R5"), "L8": ("L9", "R7"),
                    "L9": (None, None)}


def test_a_closed_sum_in_a_tree_branch_and_a_leg_starting_with_a_sum() -> None:
    ends = _ends("R1 · ((R2 · D3 + R4 · D5) · L6 · R7 + R8 · L9)")
    assert ends["R7"] == (None, "L6") and ends["L9"] == (None, "R8")
    s = loop_structure(parse("((R1 + R2) · L3 · R4 + R5) · L6"))
    assert s is not None and s.sums[1].leg_names == ("R5", "L3")  # named by its platform
    assert "L3" not in dict(s.mounts)  # it does not mount itself: its legs do


def test_a_sum_right_after_a_sum_needs_a_platform() -> None:
    with pytest.raises(NotSupportedError, match="directly by the sum"):
        loop_structure(parse("(R1 + R2) · (R3 + R4)"))


def test_leg_groups_follow_the_crosses() -> None:
    assert leg_groups(parse("R1 · L2 · (R3 × R4) · D5")) == (("R1",), ("L2",), ("R3", "R4"),
                                                                ("D5",))


@given(st.integers(min_value=2, max_value=6), st.integers(min_value=0, max_value=3),
       st.integers(min_value=1, max_value=3))
def test_any_number_of_legs_prefix_modules_and_stages(k: int, prefix: int, stages: int) -> None:
    parts = [f"R{900 + i}" for i in range(prefix)]
    n = 1
    for s in range(stages):
        legs = []
        for _ in range(k):
            legs.append(f"R{n} · D{n + 1}")
            n += 2
        parts += ["(" + " + ".join(legs) + ")", f"L{800 + s}"]
    s = loop_structure(parse(" · ".join(parts)))
    assert s is not None and len(s.sums) == stages and s.main == f"L{800 + stages - 1}"
    assert all(len(c.legs) == k for c in s.sums)
    assert len(s.closing) == k * stages and len(s.pieces) == stages + 1
