# Three platform poses about 0.9 m above the base for the six-leg inventory, with a
# 5 kg payload on the platform.
name: lift-and-tilt
units: {length: mm}
targets:
  - {name: up, xyz: [0, 0, 900], rpy: [0, 0, 0.2]}
  - {name: side, xyz: [40, -30, 880], rpy: [0.05, 0, 0.1]}
  - {name: tilt, xyz: [-30, 20, 920], rpy: [0, -0.08, 0.15]}
payload: {mass: 5.0}
torque_margin: 0.1
ik: {restarts: 2}
