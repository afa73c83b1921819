# A 6-DOF arm of the IMPROV module set (TUM; CoBRA module database from timor-python,
# MIT licence: src/acdm/catalog/sets/LICENSE-timor), written in the ACDM algebra. Each
# PowerBall (PB21, PB22, PB23) is one module with two intersecting revolute axes, so it
# is one generic term N with two joint variables (N2.1, N2.2, ...). Lengths of the
# database are in metres; this robot computes in mm. At q = 0 the arm stands upright.
name: improv-6dof
units: {length: mm}
catalogs: [acdm:improv]
expression: "L1 · N2 · L3 · N4 · L5 · N6 · L7"
modules:
  L1: {type: base}     # the base plate: its base connector faces the robot
  N2: {type: PB21}     # shoulder PowerBall (2 joints)
  L3: {type: L1}       # 350 mm upper-arm link
  N4: {type: PB22}     # elbow PowerBall
  L5: {type: L2}       # forearm link
  N6: {type: PB23}     # wrist PowerBall (the smaller one)
  L7: {type: L11}      # flange (its distal connector is the end effector's)
