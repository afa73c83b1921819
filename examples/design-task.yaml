# The task: reach these points (position only) with a 5 kg payload, keeping 20 % of
# every joint's rated torque in reserve, inside the cell's free box.
name: five-points-5kg
units: {length: mm, angle: rad}
targets:
  - {name: "front", xyz: [500, 0, 450]}
  - {name: "left", xyz: [0, 480, 500]}
  - {name: "right low", xyz: [380, -380, 150]}
  - {name: "high", xyz: [150, 100, 750]}
  - {name: "pick (tool down)", xyz: [320, 100, 220], rpy: [pi, 0, 0],
     tolerance: {position: 1.0, rotation: 0.02}}
tolerance: {position: 0.5, rotation: 0.01}   # mm, rad
payload: {mass: 5, com: [0, 0, 30]}          # kg; centre 30 mm beyond the flange
torque_margin: 0.2
workspace: {min: [-1400, -1400, 0], max: [1400, 1400, 1800]}
objectives: [modules, mass, manipulability, torque_margin]
ik: {restarts: 8, seed: 0, max_iterations: 100, attempts: 3}
