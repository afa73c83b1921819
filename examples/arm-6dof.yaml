# A 6-DOF anthropomorphic arm assembled from the paper's modules, kinematics from the
# module geometry (no D-H parameters typed by hand): acdm derives the D-H table.
# R1 base yaw (Type 1) → side surface 2 → R2 shoulder (Type 1) → side surface 4 (up) →
# link L7 → its side surface 2 → R3 elbow (Type 2, parallel to the shoulder) → side
# surface 4 (up) → R4 forearm roll (Type 2) → side surface 2 → R5 wrist pitch (Type 3)
# → side surface 4 (up) → R6 flange roll (Type 3). At q = 0 the arm stands upright.
name: arm-6dof
units: {length: mm}
expression: "R1_2 · R2_4 · L7_2 · R3_4 · R4_2 · R5_4 · R6"
modules:
  R1: {type: Type1}
  R2: {type: Type1}
  L7: {type: Link100}
  R3: {type: Type2}
  R4: {type: Type2}
  R5: {type: Type3}
  R6: {type: Type3}
tool: {xyz: [0, 0, 50]}
