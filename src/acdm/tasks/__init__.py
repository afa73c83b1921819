"""CoBRA tasks and solutions: read tasks, read and write solutions, judge a solution
against a task as Timor 1.1.1 does (see docs/tasks.md).

>>> from acdm.tasks import read_task  # doctest: +SKIP
"""

from __future__ import annotations
