# A 6-DOF arm of the IMPROV module set (TUM; CoBRA module database from timor-python,
# MIT licence: examples/modules/LICENSE-timor) that is not one of the closed IK
# families: examples/improv-6dof.yaml with the 350 mm link L1 as the forearm too (in
# place of L2). Read off the axes, axis 5 is then parallel to axis 4 (2 ∥ 3, 4 ∥ 5;
# 1 ∩ 2, 3 ∩ 4, 5 ∩ 6), so the wrist is not spherical: IK-Geo's "two parallel"
# family, solved by the 1D search.
name: improv-two-parallel
units: {length: mm}
catalogs: [acdm:improv]
expression: "L1 · N2 · L3 · N4 · L5 · N6 · L7"
modules:
  L1: {type: base}     # the base plate
  N2: {type: PB21}     # shoulder PowerBall (2 joints)
  L3: {type: L1}       # 350 mm upper-arm link
  N4: {type: PB22}     # elbow PowerBall
  L5: {type: L1}       # the same link as the forearm
  N6: {type: PB23}     # wrist PowerBall
  L7: {type: L11}      # flange
