# FANUC CRX-10iA collaborative arm (kinematics only). No spherical wrist: axes 4, 5
# and 6 meet pairwise but not in one point (the 150 mm offset along axis 5), so the
# arm is IK-Geo's "two parallel" family (2 ∥ 3, anti-parallel as in the D-H table
# below) and up to 16 solutions exist. Modified (Craig) D-H in the form of Abbes &
# Poisson, "Geometric approach for inverse kinematics of the FANUC CRX collaborative
# robot", Robotics 13(6) 91, 2024, with FANUC's data-sheet lengths: upper arm 540 mm,
# forearm 540 mm, wrist offset 150 mm, flange 160 mm; the base frame at the meeting
# point of axes 1 and 2 (FANUC's world frame, 245 mm above the mounting face, is
# left out). Joint 3 is Abbes & Poisson's θ3, the forearm's angle to the base, not
# FANUC's J3: q3 = J2 + J3 (FANUC couples J2 and J3: J3 = q3 − q2); the other joints are
# FANUC's J1, J2, J4, J5, J6. Ranges from the data sheet (J1 340°, J2 360°, J3 570°,
# J4 380°, J5 360°, J6 450° of travel), centred on the zero pose; the J3 range (±285°,
# about J2) is not a box on q3, so q3's range is ±465°, which holds every J2 + J3 the
# data sheet allows (|J2| ≤ 180°, |J3| ≤ 285°) but also pairs it does not (check
# q3 − q2 against ±285° where it matters). The tool frame is FANUC's faceplate frame:
# its z points out of the faceplate (the D-H frame 6 of the table points back into the
# wrist), a half turn about its x.
name: fanuc-crx-10ia
units: {length: mm}
expression: "R1 · R2 · R3 · R4 · R5 · R6"
modules:
  R1: {dh: {alpha: 0, a: 0, d: 0, theta: 0}, range: [-170 deg, 170 deg]}
  R2: {dh: {alpha: -pi/2, a: 0, d: 0, theta: -pi/2}, range: [-180 deg, 180 deg]}
  R3: {dh: {alpha: pi, a: 540, d: 0, theta: 0}, range: [-465 deg, 465 deg]}
  R4: {dh: {alpha: -pi/2, a: 0, d: -540, theta: 0}, range: [-190 deg, 190 deg]}
  R5: {dh: {alpha: pi/2, a: 0, d: 150, theta: 0}, range: [-180 deg, 180 deg]}
  R6: {dh: {alpha: -pi/2, a: 0, d: -160, theta: 0}, range: [-225 deg, 225 deg]}
tool: {xyz: [0, 0, 0], rpy: [pi, 0, 0]}  # faceplate z out of the flange
