# A planar 3-RPR parallel platform (3 DOF: x, y and the rotation about z). Each leg is
# a passive rotary joint on the base, an actuated prismatic joint (the leg length,
# from the base joint to the platform joint) and a passive rotary joint on the
# platform: leg = R · D · R. All rotary axes are vertical (z).
#
# Base joints A_i (mm): (0, 0), (400, 0), (200, 346.41). Platform joints b_i in the
# platform frame: (-50, -28.8675), (50, -28.8675), (0, 57.735) (a triangle of side 100
# around the platform origin). Leg length = |p + R b_i - A_i|.
name: planar-3rpr
units: {length: mm}
expression: "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10"
actuated: [D2, D5, D8]
branches:
  R1: {base: {xyz: [0, 0, 0]}, platform: {xyz: [-50, -28.8675, 0]}}
  R4: {base: {xyz: [400, 0, 0]}, platform: {xyz: [50, -28.8675, 0]}}
  R7: {base: {xyz: [200, 346.41, 0]}, platform: {xyz: [0, 57.735, 0]}}
platform_home: {xyz: [200, 115.47, 0], rpy: [0, 0, 20 deg]}   # legs not concurrent: regular
modules:
  R1: &base_joint {dh: {}}                    # axis z at the base anchor
  D2: &leg {dh: {alpha: -pi/2}}               # slides along the anchor's y turned by R1
  R3: &platform_joint {dh: {alpha: pi/2}}     # axis z again, at the end of the leg
  R4: *base_joint
  D5: *leg
  R6: *platform_joint
  R7: *base_joint
  D8: *leg
  R9: *platform_joint
  L10: {dh: {}}                               # the platform frame
