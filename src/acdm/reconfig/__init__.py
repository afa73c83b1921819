"""Reconfiguration: from the robot on the bench to the robot the next task needs.

- :mod:`acdm.reconfig.assembly`: a robot as modules and connectors (and
  :mod:`acdm.reconfig.rebuild` back to a description);
- :mod:`acdm.reconfig.costs`: what each operation costs;
- :mod:`acdm.reconfig.matching`: which connectors can stay (an exact integer program);
- :mod:`acdm.reconfig.plan`: the operations in an order that keeps a valid robot,
  checked by :mod:`acdm.reconfig.check`;
- :mod:`acdm.reconfig.api`: :func:`~acdm.reconfig.api.reconfiguration` and its result;
- :mod:`acdm.reconfig.signature`: the kinematic signature (same mechanism), also used
  by the design search.

See docs/reconfiguration.md. The package is imported lazily: ``acdm.reconfiguration``.
"""
