"""Every solution of inverse kinematics, read off the geometry of the joint axes.

- :mod:`acdm.ik.closed.screws`: a serial chain as joint axes at ``q = 0`` (product of
  exponentials), the form every solver here reads;
- :mod:`acdm.ik.closed.structure`: which axes intersect or are parallel and the IK-Geo
  family of the chain;
- :mod:`acdm.ik.closed.subproblems`: Paden–Kahan subproblems 1–4;
- :mod:`acdm.ik.closed.spherical` and :mod:`acdm.ik.closed.three_parallel`: the
  closed-form families;
- :mod:`acdm.ik.closed.dispatch`: family → closed form, whole turns into the ranges;
- :mod:`acdm.ik.closed.position` (three R joints to a point) and
  :mod:`acdm.ik.closed.pointing` (five R joints to a point and a tool axis);
- :mod:`acdm.ik.closed.reduce` (joints held fixed, joints a task does not see),
  :mod:`acdm.ik.closed.partial` (the position / pointing / fixed-joint task forms) and
  :mod:`acdm.ik.closed.fallback` (their numeric union);
- :mod:`acdm.ik.closed.every`: :func:`~acdm.ik.closed.every.ikine_all`, behind
  ``Robot.ikine_all``.
"""
