# FANUC CRX-10iA collaborative arm (kinematics only). No spherical wrist: axes 4, 5
# and 6 meet pairwise but not in one point (the 150 mm offset along axis 5), so the
# arm is IK-Geo's "two parallel" family (2 ∥ 3, anti-parallel as in the D-H table
# below) and up to 16 solutions exist. Modified (Craig) D-H in the form of Abbes &
# Poisson, "Geometric approach for inverse kinematics of the FANUC CRX collaborative
# robot", Robotics 13(6) 91, 2024, with FANUC's data-sheet lengths: upper arm 540 mm,
# forearm 540 mm, wrist offset 150 mm, flange 160 mm; the base frame at the meeting
# point of axes 1 and 2 (FANUC's world frame, 245 mm above the mounting face, is
# left out). Ranges from the data sheet (J1 340°, J2 360°, J3 570°, J4 380°, J5 360°,
# J6 450° of travel), centred on the zero pose.
name: fanuc-crx-10ia
units: {length: mm}
expression: "R1 · R2 · R3 · R4 · R5 · R6"
modules:
  R1: {dh: {alpha: 0, a: 0, d: 0, theta: 0}, range: [-170 deg, 170 deg]}
  R2: {dh: {alpha: -pi/2, a: 0, d: 0, theta: -pi/2}, range: [-180 deg, 180 deg]}
  R3: {dh: {alpha: pi, a: 540, d: 0, theta: 0}, range: [-285 deg, 285 deg]}
  R4: {dh: {alpha: -pi/2, a: 0, d: -540, theta: 0}, range: [-190 deg, 190 deg]}
  R5: {dh: {alpha: pi/2, a: 0, d: 150, theta: 0}, range: [-180 deg, 180 deg]}
  R6: {dh: {alpha: -pi/2, a: 0, d: -160, theta: 0}, range: [-225 deg, 225 deg]}
