# ABB IRB 6640-235/2.55 (kinematics only). Lengths from ABB's product specification
# of the IRB 6640 (3HAC028284-001): shoulder 780 mm above the base and 320 mm ahead of
# axis 1, upper arm 1075 mm, forearm offset 200 mm, forearm 1142.5 mm, wrist centre to
# flange 200 mm; the same numbers as IK-Geo's own IRB 6640 (ik_geo.Robot.irb6640, which
# tests/ik/closed/test_classic_arms.py checks this file against). Standard D-H, ABB's
# zero pose (upper arm vertical, forearm horizontal) and joint directions; ranges from
# the product specification. IK family: spherical + two parallel.
name: abb-irb6640
units: {length: mm}
convention: standard
expression: "R1 · R2 · R3 · R4 · R5 · R6"
modules:
  R1: {dh: {alpha: -pi/2, a: 320, d: 780, theta: 0}, range: [-170 deg, 170 deg]}
  R2: {dh: {alpha: 0, a: 1075, d: 0, theta: -pi/2}, range: [-65 deg, 85 deg]}
  R3: {dh: {alpha: -pi/2, a: 200, d: 0, theta: 0}, range: [-180 deg, 70 deg]}
  R4: {dh: {alpha: pi/2, a: 0, d: 1142.5, theta: 0}, range: [-300 deg, 300 deg]}
  R5: {dh: {alpha: -pi/2, a: 0, d: 0, theta: 0}, range: [-120 deg, 120 deg]}
  R6: {dh: {alpha: 0, a: 0, d: 200, theta: 0}, range: [-360 deg, 360 deg]}
