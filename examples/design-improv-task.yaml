# A task for examples/design-improv-inventory.yaml: reach three points (position only)
# with a 1 kg payload. No torque margin: a CoBRA database gives no rated torques, so
# the torque check is skipped (the report says so) and a margin would be refused.
name: three-points-1kg
units: {length: mm}
targets:
  - {name: front, xyz: [350, 0, 450]}
  - {name: left, xyz: [0, 380, 350]}
  - {name: high, xyz: [-200, 200, 650]}
tolerance: {position: 1.0}
payload: {mass: 1}
objectives: [modules, mass, manipulability]
ik: {restarts: 6, seed: 0, max_iterations: 100, attempts: 1}
