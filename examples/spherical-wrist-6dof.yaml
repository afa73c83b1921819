# The same modules with a spherical wrist written as one multi-DOF joint:
# (R4 × R5 × R6) puts the three wrist axes through one point.
name: spherical-wrist-6dof
units: {length: mm}
expression: "R1_2 · R2_4 · L7_2 · R3_4 · (R4_2 × R5_3 × R6)"
modules:
  R1: {type: Type1}
  R2: {type: Type1}
  L7: {type: Link100}
  R3: {type: Type2}
  R4: {type: Type2}
  R5: {type: Type3}
  R6: {type: Type3}
