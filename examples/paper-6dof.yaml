# The 6-DOF modular robot of the paper (Li, Sun, Liao, Song): Figure 1, Table 2.
# Formula (1) writes it N1 · N2 · N3 · N4 · N5 · N6 with generic modules; the joints are
# rotary, so here they are written R1 … R6. Joints 1–2 are Type 1, 3–4 Type 2, 5–6 Type 3.
# Kinematics come from the explicit modified D-H parameters of Table 2 (lengths in mm);
# the module types give masses and ratings.
name: paper-6dof
units: {length: mm, angle: rad}
expression: "R1 · R2 · R3 · R4 · R5 · R6"
modules:
  R1: {type: Type1, dh: {alpha: 0,     a: 0,   d: 420, theta: 0}}
  R2: {type: Type1, dh: {alpha: pi/2,  a: 0,   d: 0,   theta: pi/2}}
  R3: {type: Type2, dh: {alpha: pi,    a: 254, d: 0,   theta: pi/2}}
  R4: {type: Type2, dh: {alpha: pi/2,  a: 0,   d: 469, theta: 0}}
  R5: {type: Type3, dh: {alpha: pi/2,  a: 0,   d: 111, theta: 0}}
  R6: {type: Type3, dh: {alpha: -pi/2, a: 0,   d: 251, theta: 0}}
