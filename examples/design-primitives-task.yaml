# Three points (position only) with 0.2 kg for examples/design-primitives-inventory.yaml.
# No torque margin and no torque_margin objective: the database gives no rated torques.
name: primitives-three-points
units: {length: mm}
targets:
  - {name: front, xyz: [300, 0, 400]}
  - {name: left, xyz: [0, 300, 400]}
  - {name: high, xyz: [150, 150, 550]}
tolerance: {position: 1.0}
payload: {mass: 0.2}
objectives: [modules, mass, manipulability]
ik: {restarts: 6, seed: 0, max_iterations: 100, attempts: 2}
