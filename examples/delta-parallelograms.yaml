# A Delta robot with real parallelograms (3 DOF, translational): three actuated arms on
# the base, each carrying a parallelogram forearm down to the moving platform — the
# R-R-Pa-R leg of Tsai's manipulator. Per leg:
#
#   R1 · L2 · R3 · (R4 · L5 · R6 + R7 · L8 · R9) · L10 · R11
#
# R1 the actuated shoulder (axis u, tangential), L2 the upper arm, R3 the elbow (axis
# u), then the parallelogram: two rods (R · L · R, joint axes normal to the
# parallelogram's plane) from the elbow bar to the wrist bar L10, and R11 the wrist
# (axis u) on the platform L31. The sum inside each leg is a closed loop of its own: its
# bars stay parallel, so every leg turns the platform about its own u only, and three
# different u's keep the platform's orientation fixed. The parallelogram joints'
# ranges (±90°) rule out the crossed (anti-parallelogram) assembly.
#
# Geometry (mm) as delta.yaml: actuated axes at radius 200, tangential, at 0, 120, 240
# deg; upper arms 250; rods 600 (parallelogram width 80); platform joints at radius 50.
# An actuated angle of 0 holds the arm horizontal, positive angles turn it down. The
# wrist bar's centre meets the platform joint, so the platform position is the
# trilateration of the three spheres of radius 600 about the elbows (less b_i).
name: delta-parallelograms
units: {length: mm}
expression: >-
  (R1 · L2 · R3 · (R4 · L5 · R6 + R7 · L8 · R9) · L10 · R11
  + R12 · L13 · R14 · (R15 · L16 · R17 + R18 · L19 · R20) · L21 · R22
  + R23 · L24 · R25 · (R26 · L27 · R28 + R29 · L30 · R32) · L33 · R34) · L31
actuated: [R1, R12, R23]
branches:
  R1:
    base: {xyz: [200, 0, 0], rpy: [-pi/2, 0, 0]}
    platform: {xyz: [50, 0, 0], rpy: [-pi/2, 0, 0]}
  R12:
    base: {xyz: [-100, 173.205081, 0], rpy: [-pi/2, 0, 120 deg]}
    platform: {xyz: [-25, 43.30127, 0], rpy: [-pi/2, 0, 120 deg]}
  R23:
    base: {xyz: [-100, -173.205081, 0], rpy: [-pi/2, 0, 240 deg]}
    platform: {xyz: [-25, -43.30127, 0], rpy: [-pi/2, 0, 240 deg]}
  # the rods: 40 mm either side of the elbow along u, turned so that their joints'
  # axes are the parallelogram's normal; they end 40 mm either side of the wrist bar
  R4: &rod_a {base: {xyz: [0, 0, 40], rpy: [-pi/2, 0, 0]}, platform: {xyz: [0, -40, 0]}}
  R7: &rod_b {base: {xyz: [0, 0, -40], rpy: [-pi/2, 0, 0]}, platform: {xyz: [0, 40, 0]}}
  R15: *rod_a
  R18: *rod_b
  R26: *rod_a
  R29: *rod_b
platform_home: {xyz: [0, 0, -450], rpy: [0, 0, 0]}
modules:
  R1: &actuator {dh: {}}                    # axis: the anchor's z, tangential
  L2: &upper_arm {dh: {a: 250}}
  R3: &elbow {dh: {theta: pi/2}}            # axis u; 0: the rods hang down
  R4: &pa {dh: {}, range: [-90 deg, 90 deg]}   # parallelogram joints (normal axis)
  L5: &rod {dh: {a: 600}}
  R6: *pa
  R7: *pa
  L8: *rod
  R9: *pa
  L10: &wrist_bar {dh: {}}                  # the wrist bar's centre
  R11: &wrist {dh: {alpha: pi/2, theta: -pi/2}}   # axis u, at the platform joint
  R12: *actuator
  L13: *upper_arm
  R14: *elbow
  R15: *pa
  L16: *rod
  R17: *pa
  R18: *pa
  L19: *rod
  R20: *pa
  L21: *wrist_bar
  R22: *wrist
  R23: *actuator
  L24: *upper_arm
  R25: *elbow
  R26: *pa
  L27: *rod
  R28: *pa
  R29: *pa
  L30: *rod
  R32: *pa
  L33: *wrist_bar
  R34: *wrist
  L31: {dh: {}}                             # the platform frame
