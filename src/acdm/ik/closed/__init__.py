"""Every solution of inverse kinematics, read off the geometry of the joint axes.

- :mod:`acdm.ik.closed.screws`: a serial chain as joint axes at ``q = 0`` (product of
  exponentials), the form every solver here reads;
- :mod:`acdm.ik.closed.structure`: which axes intersect or are parallel and the IK-Geo
  family of the chain;
- :mod:`acdm.ik.closed.subproblems`: Paden–Kahan subproblems 1–4;
  :mod:`acdm.ik.closed.subproblem5` and :mod:`acdm.ik.closed.subproblem6`: IK-Geo's
  subproblems 5 and 6 (a quartic);
- :mod:`acdm.ik.closed.spherical`, :mod:`acdm.ik.closed.three_parallel` and
  :mod:`acdm.ik.closed.quartic_families`: the closed-form families;
- :mod:`acdm.ik.closed.search` and :mod:`acdm.ik.closed.search_families`: IK-Geo's
  1D/2D searches for the other 6R families (compiled by
  :mod:`acdm.ik.closed.search_compiled` where the compiled kernels are active);
- :mod:`acdm.ik.closed.dispatch`: family → closed form, whole turns into the ranges;
- :mod:`acdm.ik.closed.position` (three R joints to a point; skew axes by subproblem 5
  in :mod:`acdm.ik.closed.position3r`, joints with slides in
  :mod:`acdm.ik.closed.position_prismatic`), :mod:`acdm.ik.closed.pointing` (five
  joints to a point and a tool axis, axes 4 ∩ 5 on it) and
  :mod:`acdm.ik.closed.pointing5` (five R joints with the tool axis as a sixth joint);
- :mod:`acdm.ik.closed.reduce` (joints held fixed, joints a task does not see),
  :mod:`acdm.ik.closed.partial` (the position / pointing / fixed-joint task forms) and
  :mod:`acdm.ik.closed.fallback` (their numeric union);
- :mod:`acdm.ik.closed.every`: :func:`~acdm.ik.closed.every.ikine_all` and
  :func:`~acdm.ik.closed.every.ikine_all_batch`, behind ``Robot.ikine_all``;
- :mod:`acdm.ik.closed.compiled`: the same, compiled (the warm-up group ``ik-closed``);
- :mod:`acdm.ik.closed.first`: ``Robot.ikine``'s closed form first.
"""
