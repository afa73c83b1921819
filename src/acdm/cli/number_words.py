"""Several numbers after one option, written as separate words.

The options that take a list of numbers (``--q``, ``--xyz``, ``--rpy``, …) read one
value, ``--xyz "300 200 900"``. Written without the quotes, ``--xyz 300 200 900``,
argparse would keep ``300`` and reject ``200 900`` as unrecognised arguments, and it
reads ``-1e-3`` as an unknown option. :func:`join_number_words` joins the words that
follow such an option into its one value first, as long as each word is a number for
the safe reader (:func:`acdm.exact.parse_real`, angle units allowed), so ``pi/2``,
``-3*pi/4`` and ``90deg`` join too. The first word that is not a number ends the list,
so a robot file written after the numbers stays where argparse expects it; the form
``--xyz=300 200 900`` joins as well. Options are matched by their full names only (an
abbreviation that argparse would accept, ``--grav``, is left to argparse). (argparse
has no option of its own for "a list of numbers that may start with a minus sign";
``nargs="+"`` would also swallow that robot file.)
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from acdm.errors import ParseError
from acdm.exact import parse_real

__all__ = ["NUMBER_OPTIONS", "is_number_word", "join_number_words"]

#: The options whose value is a list of numbers, in every command that has them.
NUMBER_OPTIONS = frozenset({"--q", "--q0", "--xyz", "--rpy", "--quat", "--matrix", "--mask",
                            "--from", "--to", "--payload-com", "--gravity"})
_PARTS = re.compile(r"[^\s,;]+")


def is_number_word(word: str) -> bool:
    """Whether ``word`` holds only numbers (separated by commas or semicolons, as the
    options accept them), each readable by :func:`acdm.exact.parse_real`.

    >>> [is_number_word(w) for w in ("-1e-3", "pi/2", "90deg", "1,2", "robot.yaml", "--q")]
    [True, True, True, True, False, False]
    """
    parts = _PARTS.findall(word)
    if not parts or word.startswith("--"):
        return False
    for part in parts:
        try:
            parse_real(part, angle=True)
        except ParseError:
            return False
    return True


def join_number_words(argv: Sequence[str]) -> list[str]:
    """``argv`` with the number words after each option of :data:`NUMBER_OPTIONS`
    joined into that option's one value (nothing after ``--`` is touched).

    >>> join_number_words(["ik", "--xyz", "300", "-200", "1e3", "robot.yaml", "--deg"])
    ['ik', '--xyz', '300 -200 1e3', 'robot.yaml', '--deg']
    >>> join_number_words(["fk", "robot.yaml", "--q", "0 0.5 1"])
    ['fk', 'robot.yaml', '--q', '0 0.5 1']
    >>> join_number_words(["ik", "--xyz=300", "200", "900", "robot.yaml"])
    ['ik', '--xyz=300 200 900', 'robot.yaml']
    """
    out: list[str] = []
    i = 0
    while i < len(argv):
        word = argv[i]
        out.append(word)
        i += 1
        if word == "--":
            out.extend(argv[i:])
            break
        option, eq, value = word.partition("=")
        if option not in NUMBER_OPTIONS or (eq and not is_number_word(value)):
            continue
        j = i
        while j < len(argv) and is_number_word(argv[j]):
            j += 1
        if j > i:
            if eq:  # --xyz=300 200 900
                out[-1] = " ".join([word, *argv[i:j]])
            else:
                out.append(" ".join(argv[i:j]))
            i = j
    return out
