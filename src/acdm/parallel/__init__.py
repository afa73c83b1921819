"""Closed-chain (parallel) and hybrid mechanisms: the ``+`` of the algebra followed by a
platform, ``B · (C1 + … + Ck) · P``.

The model (:mod:`~acdm.parallel.model`), loop equations, forward and inverse kinematics,
mobility, Jacobians and singularities of such a mechanism, gathered in
:class:`~acdm.parallel.mechanism.ClosedChain`; :func:`acdm.load` returns a
:class:`~acdm.robots.closed.ParallelRobot` built on it. Importing this package is
cheap (numpy loads with the robot).

>>> from acdm.algebra.parser import parse
>>> closes_loops(parse("(R1 · D2 · R3 + R4 · D5 · R6) · L7"))
True
"""

from __future__ import annotations

from acdm.algebra.structure import closed_structure, closes_loops

__all__ = ["closed_structure", "closes_loops"]
