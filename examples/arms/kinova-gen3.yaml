# Kinova Gen3 7-DOF (kinematics only): the classic D-H table of Kinova's Gen3 user
# guide (the base-to-frame-1 row is the base pose, a turn by π about x; the last
# row's d is the interface flange). Joints 1, 3, 5 and 7 turn without limit (here
# ±2π); 2, 4 and 6 have the guide's ranges. Axes 5, 6 and 7 meet in one point (a
# spherical wrist); the shoulder's 11.8 mm and the elbow's 12.8 mm offsets keep
# axes 1–3 and 3–5 from doing the same. Held at a value (ikine_all(..., fixed={2: v})
# or {3: v}, 0-based), the six others are the "spherical + two intersecting" family.
name: kinova-gen3
units: {length: mm}
convention: standard
base: {rpy: [pi, 0, 0]}
expression: "R1 · R2 · R3 · R4 · R5 · R6 · R7"
modules:
  R1: {dh: {alpha: pi/2, a: 0, d: -284.8, theta: 0}, range: [-2*pi, 2*pi]}
  R2: {dh: {alpha: pi/2, a: 0, d: -11.8, theta: pi}, range: [-128.9 deg, 128.9 deg]}
  R3: {dh: {alpha: pi/2, a: 0, d: -420.8, theta: pi}, range: [-2*pi, 2*pi]}
  R4: {dh: {alpha: pi/2, a: 0, d: -12.8, theta: pi}, range: [-147.8 deg, 147.8 deg]}
  R5: {dh: {alpha: pi/2, a: 0, d: -314.3, theta: pi}, range: [-2*pi, 2*pi]}
  R6: {dh: {alpha: pi/2, a: 0, d: 0, theta: pi}, range: [-120.3 deg, 120.3 deg]}
  R7: {dh: {alpha: pi, a: 0, d: -167.4, theta: pi}, range: [-2*pi, 2*pi]}
