# Three platform poses (position and orientation) for the parallel inventory: the
# platform poses of Type3_2 · Linear300_2 · Type3_1 legs (a planar 3-RPR, 105 mm below
# the base plane) at leg strokes (100, 100, 100), (150, 120, 90) and (80, 140, 120) mm,
# rounded to 0.1 mm and 0.001 rad. The base stands on a wall, so gravity (−y) loads
# the legs in their plane.
name: three-poses
units: {length: mm}
targets:
  - {name: pose1, xyz: [0.0, 0.0, -105.0], rpy: [0.0, 0.0, 2.257]}
  - {name: pose2, xyz: [-32.3, -12.7, -105.0], rpy: [0.0, 0.0, 2.556]}
  - {name: pose3, xyz: [30.6, -16.9, -105.0], rpy: [0.0, 0.0, 2.44]}
gravity: [0, -9.80665, 0]            # the base plate stands on a wall: gravity in its plane
payload: {mass: 2.0}
torque_margin: 0.1
ik: {restarts: 4}
