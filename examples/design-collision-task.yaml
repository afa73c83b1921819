# The README example's task in a real cell: the modules' collision shapes (their
# envelope boxes) must touch neither each other nor the cell's obstacles at any
# target. Many of the arms that reach every target fold back over themselves to do
# so; the best arm when collisions are ignored collides at one target, and stays
# the best on another IK solution of that target (with `ik: {every_solution:
# false}`, the first solution only, another arm is the best; docs/design.md).
name: five-points-in-a-cell
units: {length: mm, angle: rad}
targets:
  - {name: "front", xyz: [500, 0, 450]}
  - {name: "left", xyz: [0, 480, 500]}
  - {name: "right low", xyz: [380, -380, 150]}
  - {name: "high", xyz: [150, 100, 750]}
  - {name: "pick (tool down)", xyz: [320, 100, 220], rpy: [pi, 0, 0],
     tolerance: {position: 1.0, rotation: 0.02}}
tolerance: {position: 0.5, rotation: 0.01}
payload: {mass: 5, com: [0, 0, 30]}
torque_margin: 0.2
objectives: [modules, mass, manipulability, torque_margin]
ik: {restarts: 8, seed: 0, max_iterations: 100, attempts: 3}
collision_free: true
obstacles:   # robot base frame (the base module stands on the floor at z = 0)
  - {name: floor, shape: box, size: [3000, 3000, 50], pose: {xyz: [0, 0, -30]}}
  - {name: table, shape: box, size: [400, 300, 40], pose: {xyz: [320, 100, 60]}}
  - {name: feeder, shape: cylinder, radius: 120, length: 400, pose: {xyz: [-150, 300, 200]}}
  - {name: column, shape: cylinder, radius: 60, length: 1200, pose: {xyz: [-350, -250, 600]}}
