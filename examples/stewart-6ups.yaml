# A 6-UPS Stewart–Gough platform (6 DOF). Each leg is a universal joint on the base
# (R × R), an actuated prismatic joint D (the leg length, from the U centre to the S
# centre) and a spherical joint on the platform (R × R × R), as in the paper's algebra:
# leg = (R × R) · D · (R × R × R). The six legs are written as a sum that ends on the
# platform frame L37.
#
# Geometry (mm): base joint centres a_i on a circle of radius 500 at angles
# -10, 10, 110, 130, 230, 250 deg; platform joint centres b_i on a circle of radius 300
# at -50, 50, 70, 170, 190, 290 deg (platform frame). Leg i joins a_i and b_i, so its
# length is |p + R b_i - a_i| for the platform pose (R, p).
#
# Each base anchor frame has x up and z horizontal (the U's first axis); at q = 0 a leg
# points along its anchor's x. The joint instances are kinematics-only (modified D-H),
# shared through YAML anchors (&U1 ... *U1).
name: stewart-6ups
units: {length: mm}
expression: "((R1 × R2) · D3 · (R4 × R5 × R6) + (R7 × R8) · D9 · (R10 × R11 × R12) + (R13 × R14) · D15 · (R16 × R17 × R18) + (R19 × R20) · D21 · (R22 × R23 × R24) + (R25 × R26) · D27 · (R28 × R29 × R30) + (R31 × R32) · D33 · (R34 × R35 × R36)) · L37"
actuated: [D3, D9, D15, D21, D27, D33]
platform_home: {xyz: [0, 0, 600], rpy: [0, 0, 0]}
branches:
  R1:
    base: {xyz: [492.403877, -86.824089, 0], rpy: [0, -pi/2, 80 deg]}
    platform: {xyz: [192.836283, -229.813333, 0], rpy: [pi, pi/2, 80 deg]}
  R7:
    base: {xyz: [492.403877, 86.824089, 0], rpy: [0, -pi/2, 100 deg]}
    platform: {xyz: [192.836283, 229.813333, 0], rpy: [pi, pi/2, 100 deg]}
  R13:
    base: {xyz: [-171.010072, 469.84631, 0], rpy: [0, -pi/2, 200 deg]}
    platform: {xyz: [102.606043, 281.907786, 0], rpy: [pi, pi/2, 200 deg]}
  R19:
    base: {xyz: [-321.393805, 383.022222, 0], rpy: [0, -pi/2, 220 deg]}
    platform: {xyz: [-295.442326, 52.094453, 0], rpy: [pi, pi/2, 220 deg]}
  R25:
    base: {xyz: [-321.393805, -383.022222, 0], rpy: [0, -pi/2, 320 deg]}
    platform: {xyz: [-295.442326, -52.094453, 0], rpy: [pi, pi/2, 320 deg]}
  R31:
    base: {xyz: [-171.010072, -469.84631, 0], rpy: [0, -pi/2, 340 deg]}
    platform: {xyz: [102.606043, -281.907786, 0], rpy: [pi, pi/2, 340 deg]}
modules:
  R1: &U1 {dh: {}}                                # U, first axis: anchor z
  R2: &U2 {dh: {alpha: -pi/2, theta: pi/2}}         # U, second axis
  D3: &P {dh: {alpha: pi/2}}                        # the leg length
  R4: &S1 {dh: {}}                                # S, about the leg
  R5: &S2 {dh: {alpha: -pi/2, theta: pi/2}}
  R6: &S3 {dh: {alpha: -pi/2}}
  R7: *U1
  R8: *U2
  D9: *P
  R10: *S1
  R11: *S2
  R12: *S3
  R13: *U1
  R14: *U2
  D15: *P
  R16: *S1
  R17: *S2
  R18: *S3
  R19: *U1
  R20: *U2
  D21: *P
  R22: *S1
  R23: *S2
  R24: *S3
  R25: *U1
  R26: *U2
  D27: *P
  R28: *S1
  R29: *S2
  R30: *S3
  R31: *U1
  R32: *U2
  D33: *P
  R34: *S1
  R35: *S2
  R36: *S3
  L37: {dh: {}}                                     # the platform frame
