"""Closed-chain (parallel) and hybrid mechanisms: the ``+`` of the algebra followed by a
platform, ``B · (C1 + … + Ck) · P``, any number of times, in series and nested.

The model (:mod:`~acdm.parallel.model`), loop equations, forward and inverse kinematics,
joint limits, assembly modes, mobility, Jacobians, singularities, the spanning tree,
statics and dynamics of such a mechanism, gathered in
:class:`~acdm.parallel.mechanism.ClosedChain`; :func:`acdm.load` returns a
:class:`~acdm.robots.closed.ParallelRobot` built on it. Importing this package is
cheap (numpy loads with the robot).

>>> from acdm.algebra.parser import parse
>>> closes_loops(parse("(R1 · D2 · R3 + R4 · D5 · R6) · L7"))
True
"""

from __future__ import annotations

from acdm.algebra.structure import closes_loops, loop_structure

__all__ = ["closes_loops", "loop_structure"]
