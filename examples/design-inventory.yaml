# The modules of the paper (Li, Sun, Liao, Song): its six joints and a link.
# "Which 6-DOF arms can these modules build?" - acdm design enumerates them.
#   acdm design examples/design-inventory.yaml examples/design-task.yaml -o results.db
name: paper-modules
units: {length: mm}
modules:
  Type1: 2          # the paper's Joints 1-2 (rated 580 N·m, 13 kg)
  Type2: 2          # Joints 3-4 (rated 220 N·m, 8.5 kg)
  Type3: 2          # Joints 5-6 (rated 100 N·m, 5.5 kg)
  Link100:          # the 100 mm connecting rod (0.8 kg), straight or to the side
    count: 1
    surfaces: [1, 2]
# Like the paper's robot, the first joint is a Type 1 module turning about the vertical;
# the next module is joined to its side (surface 2).
base: {type: Type1, surface: 2}
dof: 6
module_count: {min: 6, max: 7}
tool_surface: default   # the tool sits on the last module's top face
tool: {xyz: [0, 0, 50]} # a 50 mm flange
