# A 6-DOF arm of the IMPROV module set (TUM; CoBRA module database from timor-python,
# MIT licence: examples/modules/LICENSE-timor) that is not one of the closed IK
# families: examples/improv-6dof.yaml with link L2 as the upper arm and L9 as the
# forearm. Read off the axes, every consecutive pair meets (1 ∩ 2, …, 5 ∩ 6) but no
# two are parallel and no three meet in one point: IK-Geo's "two intersecting"
# family, solved by the 1D search.
name: improv-two-intersecting
units: {length: mm}
catalogs: [acdm:improv]
expression: "L1 · N2 · L3 · N4 · L5 · N6 · L7"
modules:
  L1: {type: base}     # the base plate
  N2: {type: PB21}     # shoulder PowerBall (2 joints)
  L3: {type: L2}       # upper-arm link
  N4: {type: PB22}     # elbow PowerBall
  L5: {type: L9}       # forearm link
  N6: {type: PB23}     # wrist PowerBall
  L7: {type: L11}      # flange
