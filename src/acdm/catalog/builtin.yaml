# The built-in module catalog of acdm (read by acdm.catalog.builtin_catalog()).
#
# Type1..Type3 and Link100 come from the paper (Li, Sun, Liao, Song, "Research on
# Algebraic Configuration Description Method and kinematical modeling for Modular
# Robot"): Table 1 (torques, rotation, weight, repeatability, speed, reduction ratios,
# voltage, interfaces), the appearance sizes and the joint weights m1..m6 (Joints 1-2
# are Type 1, 3-4 Type 2, 5-6 Type 3), "the effective length of link module is 100mm,
# and its weight is 0.8kg", and "barycentric position of the joints are all in the
# geometric center" (so com/inertia are left to their default, a uniform box).
#
# Choices of this project (the paper is silent), documented in docs/surfaces.md:
# - the surface layout (layout: box) and the joint axis (module z);
# - "rotation angle > 360°" is entered as the range [-2*pi, 2*pi];
# - the link's 90 x 90 mm cross-section;
# - Linear150 and Linear300: the paper lists no displacement (D) module; these two
#   are assumptions so that D terms can be modelled from geometry too.
units: {length: mm}
modules:
  Type1:
    kind: R
    description: "Joint module Type 1 (the paper's Joints 1 and 2)"
    source: "paper, Table 1 and 'The modular robot parameters'"
    envelope: [146, 146, 293]
    layout: box
    mass: 13.0
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [-2*pi, 2*pi], max_speed: 35 rpm,
            rated_torque: 580, peak_torque: 1300}
    reduction_ratios: [160, 120]
    voltage: 48
    interfaces: [RS232, CANopen, USB]
    repeatability: 0.002 deg
  Type2:
    kind: R
    description: "Joint module Type 2 (the paper's Joints 3 and 4)"
    source: "paper, Table 1 and 'The modular robot parameters'"
    envelope: [110, 110, 221]
    layout: box
    mass: 8.5
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [-2*pi, 2*pi], max_speed: 70 rpm,
            rated_torque: 220, peak_torque: 750}
    reduction_ratios: [160, 120]
    voltage: 48
    interfaces: [RS232, CANopen, USB]
    repeatability: 0.002 deg
  Type3:
    kind: R
    description: "Joint module Type 3 (the paper's Joints 5 and 6)"
    source: "paper, Table 1 and 'The modular robot parameters'"
    envelope: [90, 90, 181]
    layout: box
    mass: 5.5
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [-2*pi, 2*pi], max_speed: 80 rpm,
            rated_torque: 100, peak_torque: 420}
    reduction_ratios: [160, 120, 100]
    voltage: 48
    interfaces: [RS232, CANopen, USB]
    repeatability: 0.002 deg
  Link100:
    kind: L
    description: "Connecting rod (link) module, effective length 100 mm (mount face to top face)"
    source: "paper (length 100 mm, 0.8 kg); 90 x 90 mm cross-section: acdm assumption"
    envelope: [90, 90, 100]
    layout: box
    mass: 0.8
  Linear150:
    kind: D
    description: "Linear axis module, stroke 0..150 mm (the head moves along module z)"
    source: "acdm assumption (the paper lists no displacement module)"
    envelope: [90, 90, 250]
    layout: box
    mass: 3.5
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [0, 150], max_speed: 0.5 m/s,
            rated_force: 400, peak_force: 1000}
    voltage: 48
    interfaces: [RS232, CANopen, USB]
  Linear300:
    kind: D
    description: "Linear axis module, stroke 0..300 mm (the head moves along module z)"
    source: "acdm assumption (the paper lists no displacement module)"
    envelope: [120, 120, 400]
    layout: box
    mass: 6.0
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [0, 300], max_speed: 0.5 m/s,
            rated_force: 800, peak_force: 2000}
    voltage: 48
    interfaces: [RS232, CANopen, USB]
