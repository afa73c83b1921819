# A hybrid robot: a 2-R serial arm mounted on the 3-RPR planar platform of
# planar-3rpr.yaml. The closed part is the sum of the three R · D · R legs ending on the
# platform frame L10; the arm R11 · L12 · R13 · L14 follows it (5 actuated joints: three
# leg lengths and two arm joints, for a planar task of 3 DOF: a redundant robot).
name: hybrid-3rpr-arm
units: {length: mm}
expression: "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10 · R11 · L12 · R13 · L14"
actuated: [D2, D5, D8]          # R11 and R13, after the platform, are always actuated
branches:
  R1: {base: {xyz: [0, 0, 0]}, platform: {xyz: [-50, -28.8675, 0]}}
  R4: {base: {xyz: [400, 0, 0]}, platform: {xyz: [50, -28.8675, 0]}}
  R7: {base: {xyz: [200, 346.41, 0]}, platform: {xyz: [0, 57.735, 0]}}
platform_home: {xyz: [200, 115.47, 0], rpy: [0, 0, 20 deg]}   # legs not concurrent: regular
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
  L10: {dh: {}}                 # the platform frame
  R11: {dh: {}}                 # arm shoulder at the platform origin, axis z
  L12: {dh: {a: 150}}           # upper arm, 150 mm
  R13: {dh: {}}                 # elbow
  L14: {dh: {a: 100}}           # forearm, 100 mm, to the tool point
