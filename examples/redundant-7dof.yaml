# A redundant 7-DOF arm (shoulder yaw-pitch-roll, elbow, wrist roll-pitch-roll) from
# the built-in modules: the 6-DOF arm with a shoulder roll joint added.
name: redundant-7dof
units: {length: mm}
expression: "R1_2 · R2_4 · R3 · L8_2 · R4_4 · R5_2 · R6_4 · R7"
modules:
  R1: {type: Type1}
  R2: {type: Type1}
  R3: {type: Type2}
  L8: {type: Link100}
  R4: {type: Type2}
  R5: {type: Type3}
  R6: {type: Type3}
  R7: {type: Type3}
tool: {xyz: [0, 0, 50]}
