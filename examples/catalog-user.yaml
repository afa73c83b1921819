# A user module catalog: one "larger Type" and one "smaller Type" than the paper's
# Types 1-3 ("the joints can also be designed ... into larger or smaller Type").
# Load it with acdm.catalog.load_catalog("examples/catalog-user.yaml"); its types are
# added to the built-in ones (a type named like a built-in one would replace it).
# The numbers are illustrative, not a real product.
units: {length: mm}
modules:
  Type4:                      # larger than Type 1
    kind: R
    description: "Larger joint module (illustrative)"
    envelope: [180, 180, 360]
    layout: box               # the standard five surfaces, see docs/surfaces.md
    default_surface: 1
    joint:
      axis: [0, 0, 1]
      point: [0, 0, 0]
      range: [-2*pi, 2*pi]
      max_speed: 30 rpm
      rated_torque: 900       # N·m
      peak_torque: 2000       # N·m
    mass: 18.0                # kg; centre of mass and inertia default to a uniform box
    reduction_ratios: [160, 120]
    voltage: 48
    interfaces: [RS232, CANopen, USB]
    repeatability: 0.002 deg
  Type0:                      # smaller than Type 3
    kind: R
    description: "Smaller joint module with explicit surfaces (illustrative)"
    envelope: [70, 70, 141]
    surfaces:                 # top face and one side face, written out
      1: {xyz: [0, 0, 141], rpy: [0, 0, 0]}
      2: {xyz: [35, 0, 106], rpy: [0, pi/2, 0]}
    default_surface: 1
    joint:
      range: [-170 deg, 170 deg]
      max_speed: 90 rpm
      rated_torque: 40
      peak_torque: 180
    mass: 3.0
    com: [0, 0, 65]           # mm, module frame
    inertia: [0.006, 0.006, 0.0025, 0, 0, 0]   # kg·m² about the centre of mass
    reduction_ratios: [100]
    voltage: 48
    interfaces: [CANopen]
