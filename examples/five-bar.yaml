# A planar five-bar linkage (2 DOF): two actuated cranks R1 and R6 on the ground, two
# distal links meeting at the coupler point P. Leg R1 ends with the coupler joint R5 at
# P; leg R6 ends on its distal link L9, which is the platform body (its frame L10 sits
# at P with x along L9). All axes are vertical (z): a planar mechanism.
#
#   A1 = (0, 0), A2 = (200, 0) mm; cranks 150 mm; distal links 200 mm.
name: five-bar
units: {length: mm}
expression: "(R1 · L2 · R3 · L4 · R5 + R6 · L7 · R8 · L9) · L10"
actuated: [R1, R6]
branches:
  R1: {base: {xyz: [0, 0, 0]}}
  R6: {base: {xyz: [200, 0, 0]}}
platform_home: {xyz: [100, 250, 0], rpy: [0, 0, 2.0]}
modules:
  R1: {dh: {}}            # crank 1 joint at A1, axis z
  L2: {dh: {a: 150}}      # crank 1
  R3: {dh: {}}            # elbow B1
  L4: {dh: {a: 200}}      # distal link 1, to P
  R5: {dh: {}}            # coupler joint at P
  R6: {dh: {}}            # crank 2 joint at A2
  L7: {dh: {a: 150}}      # crank 2
  R8: {dh: {}}            # elbow B2
  L9: {dh: {a: 200}}      # distal link 2, to P
  L10: {dh: {}}           # the platform frame at P (a frame: L with zero D-H)
