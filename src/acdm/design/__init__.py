"""Configuration design search: given these modules and this task, which
configurations work, and which are best?

- :mod:`acdm.design.inventory`, :mod:`acdm.design.task`: the two input files;
- :mod:`acdm.design.enumerate`: every serial configuration, streamed as ACDM
  expressions (symmetric surfaces merged);
- :mod:`acdm.design.signature`: the kinematic signature that removes the remaining
  duplicates (assemblies that are the same mechanism);
- :mod:`acdm.design.evaluate`: one candidate against the task (IK, joint ranges,
  static torques with the payload, workspace box, objectives, a reason for every
  rejection);
- :mod:`acdm.design.runner`: the search on a Dask cluster, stored in SQLite as it runs
  (:mod:`acdm.design.store`), resumable;
- :mod:`acdm.design.pareto`, :mod:`acdm.design.report`: ranking, Pareto front, plot,
  robot files.

>>> from acdm.design import load_inventory, count_space
>>> count_space(load_inventory({"modules": {"Type2": 1, "Type3": 1}, "dof": 2}))
4
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from acdm.lazy import lazy_exports

if TYPE_CHECKING:
    from acdm.design.enumerate import Candidate, count_space, enumerate_candidates
    from acdm.design.evaluate import Evaluation, Problem, evaluate
    from acdm.design.inventory import Inventory, load_inventory
    from acdm.design.pareto import rank
    from acdm.design.runner import RunSummary, SpaceSize, run_search
    from acdm.design.signature import mechanism_signature
    from acdm.design.store import Store
    from acdm.design.task import Task, load_task
else:  # the names load their module on first use (acdm.lazy)
    __getattr__, __dir__ = lazy_exports(__name__, {
        "acdm.design.enumerate": ["Candidate", "count_space", "enumerate_candidates"],
        "acdm.design.evaluate": ["Evaluation", "Problem", "evaluate"],
        "acdm.design.inventory": ["Inventory", "load_inventory"],
        "acdm.design.pareto": ["rank"],
        "acdm.design.runner": ["RunSummary", "SpaceSize", "run_search"],
        "acdm.design.signature": ["mechanism_signature"],
        "acdm.design.store": ["Store"],
        "acdm.design.task": ["Task", "load_task"],
    })

__all__ = [
    "Candidate",
    "Evaluation",
    "Inventory",
    "Problem",
    "RunSummary",
    "SpaceSize",
    "Store",
    "Task",
    "count_space",
    "enumerate_candidates",
    "evaluate",
    "load_inventory",
    "load_task",
    "mechanism_signature",
    "rank",
    "run_search",
]
