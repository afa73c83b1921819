"""A count of changes to the solver constants (:mod:`acdm.ik.solver`, :mod:`acdm.ik.lm`),
so that the compiled one-call path (:mod:`acdm.ik.single`), which packs them once per
kind of call, notices a change for the price of comparing two integers instead of
reading every constant again on every call (a tenth of a 0-iteration call).

The modules' type is made a :class:`types.ModuleType` subclass whose ``__setattr__``
and ``__delattr__`` count (the documented way to customise a module's attribute
access, :pep:`549`'s predecessor in the data model); the constants are changed only by
tests (``monkeypatch.setattr``), every assignment counts.

>>> import acdm.ik.lm as lm
>>> before = REVISION[0]
>>> lm.LAMBDA_ERROR = lm.LAMBDA_ERROR
>>> REVISION[0] == before + 1
True
"""

from __future__ import annotations

import sys
import types

__all__ = ["REVISION", "count_changes"]

#: Assignments to the counted modules' attributes so far.
REVISION = [0]


class _Counted(types.ModuleType):
    def __setattr__(self, name: str, value: object) -> None:
        super().__setattr__(name, value)
        REVISION[0] += 1

    def __delattr__(self, name: str) -> None:
        super().__delattr__(name)
        REVISION[0] += 1


def count_changes(module_name: str) -> None:
    """Count the assignments to the attributes of the (imported) module ``module_name``."""
    sys.modules[module_name].__class__ = _Counted
