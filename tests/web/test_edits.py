"""What an edited expression leaves behind (:mod:`acdm.web.edits`)."""

from __future__ import annotations

from acdm.web import edits
from acdm.web.edits import drop_removed


def test_entries_of_removed_instances_are_dropped_each_time() -> None:
    robot = {"expression": "R1 · R2", "modules": {"R1": {"type": "Type1"},
                                                  "R3": {"type": "Type2"}},
             "actuated": ["R1", "R3"], "attach": {"R3": 2}}
    for _ in range(2):  # the second time from the kept parse: the same answer
        out, notes = drop_removed(robot)
        assert out["modules"] == {"R1": {"type": "Type1"}}
        assert out["actuated"] == ["R1"] and out["attach"] == {}
        assert notes == ["R3 is no longer actuated (not in the expression)"]
    assert edits._term_names("R1 · R2") == frozenset({"R1", "R2"})
    assert edits._term_names.cache_info().hits >= 1


def test_an_expression_that_does_not_parse_is_left_as_it_is() -> None:
    robot = {"expression": "R1 · (R2", "modules": {"R9": {"type": "Type1"}}}
    for _ in range(2):
        assert drop_removed(robot) == (robot, [])
    assert edits._term_names("R1 · (R2") is None
