# A Delta robot (3 DOF, translational): three actuated arms on the base, each carrying
# a parallelogram forearm down to the moving platform. Kinematically each parallelogram
# is two universal joints (R × R) with the first axis of the elbow joint and the last
# axis of the wrist joint parallel to the actuated axis and the other two parallel to
# each other, so every leg is R · L · (R × R) · L · (R × R) (a 3-RUU leg), which keeps
# the platform's orientation fixed.
#
# Geometry (mm): actuated axes at radius 200 from the centre, tangential, at 0, 120,
# 240 deg; upper arms 250; forearms 600; platform joints at radius 50. An actuated
# angle of 0 holds the arm horizontal, positive angles turn it down. With every joint at
# 0 the forearms hang straight down (the elbow and wrist offsets of R3 and R7).
#
# The R·L·(R×R)·L·(R×R) legs also admit other operation modes of the 3-RUU mechanism
# (rotated platforms), which forward kinematics may list among the assembly modes; a real
# Delta's parallelograms exclude them. Start from a pose near the one you expect.
name: delta
units: {length: mm}
expression: >-
  (R1 · L2 · (R3 × R4) · L5 · (R6 × R7) + R8 · L9 · (R10 × R11) · L12 · (R13 × R14)
  + R15 · L16 · (R17 × R18) · L19 · (R20 × R21)) · L22
actuated: [R1, R8, R15]
branches:
  R1:
    base: {xyz: [200, 0, 0], rpy: [-pi/2, 0, 0]}
    platform: {xyz: [50, 0, 0], rpy: [-pi/2, 0, 0]}
  R8:
    base: {xyz: [-100, 173.205081, 0], rpy: [-pi/2, 0, 120 deg]}
    platform: {xyz: [-25, 43.30127, 0], rpy: [-pi/2, 0, 120 deg]}
  R15:
    base: {xyz: [-100, -173.205081, 0], rpy: [-pi/2, 0, 240 deg]}
    platform: {xyz: [-25, -43.30127, 0], rpy: [-pi/2, 0, 240 deg]}
platform_home: {xyz: [0, 0, -450], rpy: [0, 0, 0]}
modules:
  R1: &actuator {dh: {}}                # axis: the anchor's z, tangential
  L2: &upper_arm {dh: {a: 250}}
  R3: &elbow1 {dh: {theta: pi/2}}       # parallel to the actuated axis; 0: forearm down
  R4: &elbow2 {dh: {alpha: -pi/2}}      # across the parallelogram
  L5: &forearm {dh: {a: 600}}
  R6: &wrist1 {dh: {}}                  # parallel to R4
  R7: &wrist2 {dh: {alpha: pi/2, theta: -pi/2}}   # parallel to the actuated axis
  R8: *actuator
  L9: *upper_arm
  R10: *elbow1
  R11: *elbow2
  L12: *forearm
  R13: *wrist1
  R14: *wrist2
  R15: *actuator
  L16: *upper_arm
  R17: *elbow1
  R18: *elbow2
  L19: *forearm
  R20: *wrist1
  R21: *wrist2
  L22: {dh: {}}                         # the platform frame
