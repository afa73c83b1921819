# Trees: two arms on a common trunk, B · (C1 + C2). The trunk's last module carries
# both arms, each on one of its surfaces; `dof` and `module_count` count the whole tree.
#   acdm design examples/design-tree-inventory.yaml examples/design-tree-task.yaml -o t.db
name: two-arms
units: {length: mm}
modules: {Type1: 1, Type3: 2, Link100: 1}
surfaces: [1, 2, 4]
dof: 3
module_count: {min: 3, max: 4}
arms: 2                          # arms on the trunk (1, the default: serial chains)
arm_modules: {min: 1, max: 2}    # each arm's module count (trunk: the trunk's)
