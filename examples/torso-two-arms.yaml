# A tree: a torso joint and a neck link carrying two 3-DOF arms (two end effectors,
# R4 and R7). The sum ends the expression, so its branches do not rejoin. `attach`
# mounts each branch on its own side surface of the link L8 (+y and -y).
name: torso-two-arms
units: {length: mm}
expression: "R1 · L8 · (R2_2 · R3_2 · R4 + R5_2 · R6_2 · R7)"
attach: {R2: 3, R5: 5}
modules:
  R1: {type: Type1}
  L8: {type: Link100}
  R2: {type: Type2}
  R3: {type: Type2}
  R4: {type: Type3}
  R5: {type: Type2}
  R6: {type: Type2}
  R7: {type: Type3}
