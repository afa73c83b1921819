# A hybrid arm whose wrist is a 2-DOF parallel mechanism: a 2-R arm (R1 vertical, R3
# the elbow) carries a pan-tilt wrist made of a passive universal joint (R5 × R6) at
# the forearm's tip and two actuated UPS legs ((R × R) · D · (R × R × R)) behind it.
# The wrist plate L19 pivots on the universal joint; the legs' lengths tilt it:
#
#   R1 · L2 · R3 · L4 · ((R5 × R6) + (R7 × R8) · D9 · (R10 × R11 × R12)
#                        + (R13 × R14) · D15 · (R16 × R17 × R18)) · L19
#
# Arm (mm): R1 about z, 300 up to the elbow R3 (horizontal axis), forearm L4 of 250
# along the elbow frame's x. Wrist, in the forearm tip's frame (x along the forearm):
# the universal joint's centre at the tip; leg bases at (-100, 0, 40) and (-100, 40, 0),
# their plate joints at (50, 0, 40) and (50, 40, 0) in the plate frame (equal to the
# tip frame at the neutral pose). The tool is 80 mm along the plate's x.
name: arm-parallel-wrist
units: {length: mm}
expression: >-
  R1 · L2 · R3 · L4 · ((R5 × R6) + (R7 × R8) · D9 · (R10 × R11 × R12)
  + (R13 × R14) · D15 · (R16 × R17 × R18)) · L19
actuated: [D9, D15]            # R1 and R3 (the arm) are always actuated
tool: {xyz: [80, 0, 0]}
branches:
  R5: {platform: {rpy: [-pi/2, pi/2, 0]}}      # the universal joint's frame at rest
  R7:
    base: {xyz: [-100, 0, 40]}
    platform: {xyz: [50, 0, 40], rpy: [0, 0, pi]}
  R13:
    base: {xyz: [-100, 40, 0]}
    platform: {xyz: [50, 40, 0], rpy: [0, 0, pi]}
platform_home: {xyz: [250, 0, 300], rpy: [pi/2, 0, 0]}   # the tip frame at q = 0
modules:
  R1: {dh: {}}                                  # base, vertical
  L2: {dh: {d: 300}}                            # column
  R3: {dh: {alpha: pi/2}}                       # elbow, horizontal
  L4: {dh: {a: 250}}                            # forearm; its frame: x along it
  R5: {dh: {}, cone: {angle: 40 deg, axis: [1, 0, 0]}}   # universal joint, ±40° tilt
  R6: {dh: {alpha: -pi/2, theta: pi/2}}
  R7: &U1 {dh: {}}
  R8: &U2 {dh: {alpha: -pi/2, theta: pi/2}}
  D9: &P {dh: {alpha: pi/2}, range: [100, 200]}   # stroke 100..200 mm
  R10: &S1 {dh: {}}
  R11: &S2 {dh: {alpha: -pi/2, theta: pi/2}}
  R12: &S3 {dh: {alpha: -pi/2}}
  R13: *U1
  R14: *U2
  D15: *P
  R16: *S1
  R17: *S2
  R18: *S3
  L19: {dh: {}}                                 # the wrist plate
