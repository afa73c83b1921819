# Kinova Jaco (6 DOF, the 60° wrist), its standard D-H table as Kinova publishes it
# ("DH Parameters of Jaco", version 1.0.8, 2013; as the Robotics Toolbox's models/DH/Jaco.py
# gives it): D1 = 0.2755, D2 = 0.41, D3 = 0.2073, D4 = D5 = 0.0743, D6 = 0.1687, e2 = 0.0098 m,
# wrist angle 2a = 60°; d4b = D3 + D4·sin a/sin 2a, d5b = (D4 + D5)·sin a/sin 2a,
# d6b = D5·sin a/sin 2a + D6. Joint 1 turns against the table's z (flip).
name: jaco
units: {length: m}
convention: standard
expression: R1 · R2 · R3 · R4 · R5 · R6
modules:
  R1: {dh: {alpha: pi/2, a: 0,    d: 0.2755,               theta: 0, flip: true}}
  R2: {dh: {alpha: pi,   a: 0.41, d: 0,                    theta: -pi/2}}
  R3: {dh: {alpha: pi/2, a: 0,    d: -0.0098,              theta: pi/2}}
  R4: {dh: {alpha: pi/3, a: 0,    d: -0.2501971250007892,  theta: 0}}
  R5: {dh: {alpha: pi/3, a: 0,    d: -0.08579425000157839, theta: -pi}}
  R6: {dh: {alpha: pi,   a: 0,    d: -0.2115971250007892,  theta: 100 deg}}
