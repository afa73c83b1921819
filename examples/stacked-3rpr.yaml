# Two planar 3-RPR stages in series (6 DOF in the plane: 3 for the middle platform L10,
# 3 more for the top platform L20 on it). The first stage is planar-3rpr.yaml; the
# second stands on its platform: three R · D · R legs from joints on L10 to the top
# platform L20. Two closed sums in series:
#
#   (R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10
#     · (R11 · D12 · R13 + R14 · D15 · R16 + R17 · D18 · R19) · L20
#
# Second stage (mm, in L10's frame): base joints (-60, -40), (60, -40), (0, 60); top
# platform joints (-20, -11.547), (20, -11.547), (0, 23.094) in L20's frame (a triangle
# of side 40). Leg length = distance of a leg's two joints.
name: stacked-3rpr
units: {length: mm}
expression: >-
  (R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10
  · (R11 · D12 · R13 + R14 · D15 · R16 + R17 · D18 · R19) · L20
actuated: [D2, D5, D8, D12, D15, D18]
branches:
  R1: {base: {xyz: [0, 0, 0]}, platform: {xyz: [-50, -28.8675, 0]}}
  R4: {base: {xyz: [400, 0, 0]}, platform: {xyz: [50, -28.8675, 0]}}
  R7: {base: {xyz: [200, 346.41, 0]}, platform: {xyz: [0, 57.735, 0]}}
  R11: {base: {xyz: [-60, -40, 0]}, platform: {xyz: [-20, -11.547, 0]}}
  R14: {base: {xyz: [60, -40, 0]}, platform: {xyz: [20, -11.547, 0]}}
  R17: {base: {xyz: [0, 60, 0]}, platform: {xyz: [0, 23.094, 0]}}
platform_home:                   # nominal poses of both platforms (base frame)
  L10: {xyz: [200, 115.47, 0], rpy: [0, 0, 20 deg]}
  L20: {xyz: [205, 120, 0], rpy: [0, 0, 35 deg]}
modules:
  R1: &base_joint {dh: {}}
  D2: &leg {dh: {alpha: -pi/2}}
  R3: &platform_joint {dh: {alpha: pi/2}}
  R4: *base_joint
  D5: *leg
  R6: *platform_joint
  R7: *base_joint
  D8: *leg
  R9: *platform_joint
  L10: {dh: {}}                   # the middle platform
  R11: *base_joint
  D12: *leg
  R13: *platform_joint
  R14: *base_joint
  D15: *leg
  R16: *platform_joint
  R17: *base_joint
  D18: *leg
  R19: *platform_joint
  L20: {dh: {}}                   # the top platform
