# A module set too large to enumerate: three of each of the paper's joints, three links
# and a linear axis, 6 or 7 joints in 6 to 9 modules - about a billion assemblies
# (19.5 million after merging symmetric surfaces). Searched by the evolutionary search:
#   acdm design examples/design-large-inventory.yaml examples/design-task.yaml \
#       --search evolve --evaluations 400 -o large.db
name: paper-modules-large
units: {length: mm}
modules:
  Type1: 3          # rated 580 N·m, 13 kg
  Type2: 3          # rated 220 N·m, 8.5 kg
  Type3: 3          # rated 100 N·m, 5.5 kg
  Link100:          # the 100 mm connecting rod (0.8 kg), straight or to the side
    count: 3
    surfaces: [1, 2]
  Linear150: 1      # a 150 mm linear axis
# As in the paper, the first joint is a Type 1 turning about the vertical.
base: {type: Type1, surface: 2}
dof: {min: 6, max: 7}
module_count: {min: 6, max: 9}
tool_surface: default
tool: {xyz: [0, 0, 50]}
