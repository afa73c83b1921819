# The paper's six joints (no link), the first a Type 1 on the floor turning about the
# vertical, the next module on its side: 6-DOF arms for the collision example.
#   acdm design examples/design-collision-inventory.yaml examples/design-collision-task.yaml -o c.db
name: six-joints
units: {length: mm}
modules: {Type1: 2, Type2: 2, Type3: 2}
base: {type: Type1, surface: 2}
dof: 6
tool: {xyz: [0, 0, 50]}
