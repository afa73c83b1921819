"""Fuzzing: random and mutated text never raises anything but an AcdmError.

Each test runs 3,000 examples in CI (``ACDM_FUZZ_SCALE`` multiplies them; see
``tests/fuzzing.py``); together they stay well under a minute.
"""

from __future__ import annotations

import random

from hypothesis import given
from hypothesis import strategies as st

from acdm.algebra import parse, to_ascii, to_unicode
from acdm.errors import AcdmError, ParseError
from tests.fuzzing import fuzz

from .strategies import Shape, build, count_terms

ALPHABET = [
    *"RDLNQXxrwab_0123456789^{}",
    *"·⋅*.×+()=;#",
    " ", " ", "\t", "\n", "\r",
    *"¹²³⁰₀₁₂₃",
    "\u2022", "\u2219", "\u2715", "\u0445", "\u0425", "\uff0b", "\uff08",
    "\u00a0", "\u3000", "\u2028", "\x00", "\x07", "\u200b", "é", "-", "/", "[",
]
SEEDS = [
    "N1 · N2 · N3 · N4 · N5 · N6",
    "R1 · R2 · (R3 × R4) · L5 · R6",
    "R1·(R2×R3)·L4 + D5",
    "wrist = R5 × R6\narm = R1 · R2 · L3\narm · wrist",
    "R^1_2 * R_3^4 * R^{12}_{5} * R1_2 * R¹₂ x R¹²₃",
    "base = R1\nbase · (R2 + R3 · L4) · D5 ; # done",
    "(R1 x R2)x(R3) . L4",
    "R",
    "R_2",
]



def _random_shape(rng: random.Random, budget: int) -> Shape:
    if budget <= 1 or rng.random() < 0.3:
        if rng.random() < 0.2:
            return ("cross", [("term", rng.choice("RDN"), None) for _ in range(rng.randint(2, 3))])
        return ("term", rng.choice("RDLN"), rng.choice([None, None, 0, 1, 2, 13]))
    op = rng.choice(["serial", "parallel"])
    return (op, [_random_shape(rng, budget // 2) for _ in range(rng.randint(2, 3))])


def _pool(size: int) -> list[str]:
    """Deterministic random canonical expressions, printed both ways."""
    rng = random.Random(20240601)
    texts = []
    for _ in range(size):
        shape = _random_shape(rng, 12)
        positions = rng.sample(range(1, 500), count_terms(shape))
        expr = build(shape, positions)
        texts += [to_unicode(expr), to_ascii(expr)]
    return texts


POOL = SEEDS + _pool(150)
random_text = st.text(alphabet=st.sampled_from(ALPHABET), max_size=40)
_EDIT = st.tuples(st.sampled_from(["insert", "delete", "replace", "duplicate"]),
                  st.integers(min_value=0, max_value=200), st.sampled_from(ALPHABET))


@st.composite
def mutated(draw: st.DrawFn) -> str:
    """A valid expression with one to four random edits."""
    chars = list(draw(st.sampled_from(POOL)))
    for op, where, char in draw(st.lists(_EDIT, min_size=1, max_size=4)):
        at = where % (len(chars) + 1)
        if op == "insert":
            chars.insert(at, char)
        elif at < len(chars):
            if op == "delete":
                del chars[at]
            elif op == "replace":
                chars[at] = char
            else:
                chars.insert(at, chars[at])
    return "".join(chars)


def check(text: str) -> None:
    try:
        e = parse(text)
    except AcdmError as err:
        assert isinstance(err, ParseError)
        rendered = str(err)
        assert err.message in rendered
        if err.line is not None:
            assert 1 <= err.line <= max(1, len(text.splitlines()))
            assert err.column is not None and err.column >= 1
        for word in err.expected:
            assert not word.startswith(("_", "$")) and not word.isupper()
        return
    assert parse(str(e)) == e
    assert parse(to_ascii(e)) == e


FUZZ = fuzz(3_000)


@FUZZ
@given(random_text)
def test_random_text_raises_only_acdm_errors(text: str) -> None:
    check(text)


@FUZZ
@given(mutated())
def test_mutated_expressions_raise_only_acdm_errors(text: str) -> None:
    check(text)
