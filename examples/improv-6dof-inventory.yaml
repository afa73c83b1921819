# An inventory for CoBRA tasks: IMPROV modules (TUM; from timor-python, MIT licence:
# src/acdm/catalog/sets/LICENSE-timor) for 6-joint arms: three PowerBalls (two joints
# each), two links and two end-effector links, on the base plate. 'count: 0' leaves
# out every type the 'modules' list does not name.
name: improv-6dof
units: {length: m}
catalogs: [acdm:improv]
count: 0
modules: {base: 1, PB21: 1, PB22: 1, PB23: 1, L1: 1, L2: 1, L11: 1, L3: 1}
base: base                   # the base plate first
dof: 6                       # three PowerBalls
module_count: {min: 5, max: 7}   # up to two links between them
