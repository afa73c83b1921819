# The paper's robot exactly as Formula (1) writes it: generic modules N1 … N6, whose
# kind (rotary) comes from the module types they are bound to.
name: paper-6dof-formula1
expression: "N1 · N2 · N3 · N4 · N5 · N6"
modules:
  N1: {type: Type1, dh: {alpha: 0,     a: 0,   d: 420, theta: 0}}
  N2: {type: Type1, dh: {alpha: pi/2,  a: 0,   d: 0,   theta: 90 deg}}
  N3: {type: Type2, dh: {alpha: pi,    a: 254, d: 0,   theta: 90 deg}}
  N4: {type: Type2, dh: {alpha: pi/2,  a: 0,   d: 469, theta: 0}}
  N5: {type: Type3, dh: {alpha: pi/2,  a: 0,   d: 111, theta: 0}}
  N6: {type: Type3, dh: {alpha: -pi/2, a: 0,   d: 251, theta: 0}}
