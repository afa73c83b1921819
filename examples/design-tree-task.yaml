# Two points on opposite sides of the base at the height of the trunk's top: the tool
# points of R1 · (R2_1 · L3_1 + R4_1) (Type1; Type3 and Link100 on its surface 2, Type3
# on its surface 4) at q = (0.3, 0.6, -0.8) rad, rounded to mm. On a tree each target
# is reached by one of the arms (the first that gets there), the others at rest.
name: both-sides
units: {length: mm}
targets:
  - {name: right, xyz: [338, 105, 220]}
  - {name: left, xyz: [-243, -75, 220]}
payload: {mass: 0.5}
torque_margin: 0.1
ik: {restarts: 3}
