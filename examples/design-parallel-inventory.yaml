# Parallel mechanisms: three legs of the same pattern between the base and a platform,
# (C1 + C2 + C3) · P, from six rotary and three linear modules. Each leg stands on a
# base mount (a circle of radius 400 mm, every 120°, the mount frame turned to face the
# centre) and ends on a platform mount (radius 120 mm, the leg's end frame upside down
# in the platform frame); its linear module is the actuated joint. `dof` counts the
# actuated joints; a candidate is kept where its mobility by rank equals it.
#   acdm design examples/design-parallel-inventory.yaml examples/design-parallel-task.yaml -o p.db
name: three-legs
units: {length: mm}
modules:
  Type3: {count: 6, surfaces: [1, 2]}
  Linear300: {count: 3, surfaces: [2]}
dof: 3
parallel:
  legs: 3                          # legs (a list such as [3, 6] asks for several counts)
  leg_modules: 3                   # modules per leg ({min, max} works too)
  platform: frame                  # a kinematics-only platform frame (or a module type)
  base_radius: 400
  platform_radius: 120
  base_rpy: [0, 0, pi]             # each base mount faces the centre
  platform_rpy: [pi, 0, 0]         # each leg's end frame, upside down on the platform
  actuated: D                      # the prismatic joint of each leg is driven
  home: {xyz: [0, 0, -105], rpy: [0, 0, 2.4]}   # the robots' platform_home (reference assembly)
