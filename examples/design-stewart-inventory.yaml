# Six-leg families (Stewart–Gough platforms and their relatives) from 30 rotary and 6
# linear modules: legs of six modules, × groups of two (universal joints, R × R) and
# three (spherical joints, R × R × R) allowed, all six legs alike, on the mount angles
# of examples/stewart-6ups.yaml; each leg's linear module is driven.
#   acdm design examples/design-stewart-inventory.yaml examples/design-stewart-task.yaml -o s.db
name: six-legs
units: {length: mm}
modules:
  Type3: {count: 30, surfaces: [2]}
  Linear300: {count: 6, surfaces: [1]}
dof: 6
parallel:
  legs: 6
  leg_modules: 6
  cross: [2, 3]                    # U = R × R and S = R × R × R groups
  identical_legs: true             # six equal legs (else the families multiply)
  base_radius: 500
  platform_radius: 250
  base_angles: [-10 deg, 10 deg, 110 deg, 130 deg, 230 deg, 250 deg]
  platform_angles: [-50 deg, 50 deg, 70 deg, 170 deg, 190 deg, 290 deg]
  actuated: D
  home: {xyz: [0, 0, 900]}
