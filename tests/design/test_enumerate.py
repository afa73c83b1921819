"""The enumeration: the same set as brute force, no duplicates, nothing missing."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.algebra import parse, to_ascii
from acdm.design.enumerate import candidate_from_key, count_space, enumerate_candidates
from acdm.design.evaluate import Problem
from acdm.design.inventory import load_inventory
from acdm.design.runner import census_batch
from acdm.design.task import load_task
from acdm.errors import FileError
from tests.design.helpers import SMALL, brute_force, signature, small_inventory


def _assembly(c):  # the candidate without its stream index
    return (c.types, c.surfaces)


@pytest.mark.parametrize("name", sorted(SMALL))
def test_unpruned_stream_is_brute_force(name: str) -> None:
    inv = small_inventory(name)
    stream = [_assembly(c) for c in enumerate_candidates(inv, prune=False)]
    brute = [_assembly(c) for c in brute_force(inv)]
    assert len(stream) == len(set(stream)), "the stream repeats an assembly"
    assert set(stream) == set(brute)
    assert count_space(inv, prune=False) == len(brute)


@pytest.mark.parametrize("name", sorted(SMALL))
def test_pruned_stream_then_signature_gives_one_per_mechanism(name: str) -> None:
    """Brute force grouped by kinematic signature against the search's census: the same
    mechanisms, each once."""
    inv = small_inventory(name)
    classes = {signature(inv, c) for c in brute_force(inv)}
    stream = list(enumerate_candidates(inv))
    assert count_space(inv) == len(stream) == len({c.key for c in stream})
    rows, _ = census_batch(Problem.of(inv, load_task({"targets": [{"xyz": [0, 0, 0]}]})),
                           stream)
    first: dict[str, int] = {}
    for idx, _key, sig in rows:
        first.setdefault(sig, idx)
    representatives = [c for c in stream if first[rows[c.index][2]] == c.index]
    sigs = [rows[c.index][2] for c in representatives]
    assert len(sigs) == len(set(sigs)), "two representatives of one mechanism"
    assert set(sigs) == classes, "a mechanism is missing or unknown to brute force"
    if name != "linear-axis":  # lateral surfaces of the rotary modules do merge
        assert len(stream) < count_space(inv, prune=False)


def test_keys_and_expressions_are_canonical() -> None:
    inv = small_inventory("fixed-base")
    for c in enumerate_candidates(inv):
        assert to_ascii(parse(c.expression)) == c.expression
        back = candidate_from_key(c.key, c.index)
        assert back == c
        assert c.key.startswith(c.expression + " | ")


def test_constraints_are_respected() -> None:
    inv = load_inventory({"modules": {"Type1": 2, "Type3": {"count": 1, "surfaces": [1]},
                                      "Link100": 2},
                          "dof": {"min": 2, "max": 3}, "module_count": {"min": 3, "max": 4},
                          "base": {"type": "Type1", "surface": 2}})
    seen = 0
    for c in enumerate_candidates(inv, prune=False):
        seen += 1
        assert 2 <= c.dof <= 3 and 3 <= c.modules <= 4
        assert c.types[0] == "Type1" and c.surfaces[0] == 2
        assert c.types.count("Type1") <= 2 and c.types.count("Link100") <= 2
        for t, s in zip(c.types[:-1], c.surfaces[:-1], strict=True):
            assert s in ((1,) if t == "Type3" else (1, 2, 3, 4, 5))
        assert c.surfaces[-1] == 1  # tool on the default surface
    assert seen == count_space(inv, prune=False) > 0


def test_indices_are_the_stream_order() -> None:
    inv = small_inventory("two-links-tool-offset")
    indices = [c.index for c in enumerate_candidates(inv)]
    assert indices == list(range(len(indices)))
    again = [c.key for c in enumerate_candidates(inv)]
    assert again == [c.key for c in enumerate_candidates(inv)]


def test_stream_is_lazy() -> None:
    """A space of about two million candidates starts streaming at once."""
    inv = load_inventory({"modules": {"Type1": 2, "Type2": 2, "Type3": 2, "Link100": 2},
                          "dof": 6})
    assert count_space(inv) > 1_000_000
    first = list(itertools.islice(enumerate_candidates(inv), 5))
    assert [c.index for c in first] == [0, 1, 2, 3, 4]


@settings(max_examples=25, deadline=None)
@given(counts=st.lists(st.integers(0, 2), min_size=4, max_size=4),
       dof=st.tuples(st.integers(0, 4), st.integers(0, 4)),
       mods=st.tuples(st.integers(1, 4), st.integers(1, 4)),
       tool_any=st.booleans(), surfaces=st.sets(st.integers(1, 5), min_size=1))
def test_counting_matches_streaming(counts: list[int], dof: tuple[int, int],
                                    mods: tuple[int, int], tool_any: bool,
                                    surfaces: set[int]) -> None:
    names = ["Type2", "Type3", "Link100", "Linear150"]
    spec = {"modules": dict(zip(names, counts, strict=True)),
            "dof": {"min": min(dof), "max": max(dof)},
            "module_count": {"min": min(mods), "max": max(mods)},
            "surfaces": sorted(surfaces), "tool_surface": "any" if tool_any else "default"}
    try:
        inv = load_inventory(spec)
    except FileError:  # an inventory that allows nothing is refused with a message
        return
    for prune in (False, True):
        stream = [_assembly(c) for c in enumerate_candidates(inv, prune=prune)]
        assert len(stream) == len(set(stream)) == count_space(inv, prune=prune)
    assert {_assembly(c) for c in enumerate_candidates(inv, prune=False)} == {
        _assembly(c) for c in brute_force(inv)}
