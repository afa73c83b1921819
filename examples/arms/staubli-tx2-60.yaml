# Stäubli TX2-60 (kinematics only). Dimensions from Stäubli's TX2-60 data sheet (the
# same arm as the TX60): shoulder axis 375 mm above the base, arm 290 mm, forearm
# 310 mm, wrist centre to flange 70 mm, and the 20 mm lateral offset between the
# shoulder and elbow (along axis 2). Standard D-H; Stäubli's zero pose (the arm
# upright, "candle"); ranges from the data sheet. IK family: spherical + two parallel
# (axes 1 ∩ 2 as well).
name: staubli-tx2-60
units: {length: mm}
convention: standard
expression: "R1 · R2 · R3 · R4 · R5 · R6"
modules:
  R1: {dh: {alpha: -pi/2, a: 0, d: 375, theta: 0}, range: [-180 deg, 180 deg]}
  R2: {dh: {alpha: 0, a: 290, d: 0, theta: -pi/2}, range: [-127.5 deg, 127.5 deg]}
  R3: {dh: {alpha: pi/2, a: 0, d: 20, theta: pi/2}, range: [-142.5 deg, 142.5 deg]}
  R4: {dh: {alpha: -pi/2, a: 0, d: 310, theta: 0}, range: [-270 deg, 270 deg]}
  R5: {dh: {alpha: pi/2, a: 0, d: 0, theta: 0}, range: [-121 deg, 132.5 deg]}
  R6: {dh: {alpha: 0, a: 0, d: 70, theta: 0}, range: [-270 deg, 270 deg]}
