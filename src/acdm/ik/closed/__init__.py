"""Every solution of inverse kinematics, read off the geometry of the joint axes.

- :mod:`acdm.ik.closed.screws`: a serial chain as joint axes at ``q = 0`` (product of
  exponentials), the form every solver here reads;
- :mod:`acdm.ik.closed.structure`: which axes intersect or are parallel and the IK-Geo
  family of the chain;
- :mod:`acdm.ik.closed.subproblems`: Paden–Kahan subproblems 1–4;
- :mod:`acdm.ik.closed.spherical` and :mod:`acdm.ik.closed.three_parallel`: the
  closed-form families;
- :mod:`acdm.ik.closed.every`: :func:`~acdm.ik.closed.every.ikine_all` and
  :func:`~acdm.ik.closed.every.ikine_all_batch`, behind ``Robot.ikine_all``, and the
  dispatch table :data:`~acdm.ik.closed.every.CLOSED`;
- :mod:`acdm.ik.closed.compiled`: the same, compiled (the warm-up group ``ik-closed``);
- :mod:`acdm.ik.closed.first`: ``Robot.ikine``'s closed form first.
"""
