# Design search over the geometric-primitives module database (from timor-python, MIT
# licence: src/acdm/catalog/sets/LICENSE-timor); its module names have spaces. The figures
# of issue #26 in docs/design.md were measured with this file and
# examples/design-primitives-task.yaml.
name: primitives
catalogs: [acdm:geometric-primitives]
count: 1                     # every module type of the database, once ...
modules:
  Revolute Joint: 3          # ... but three revolute joints
base: Base
dof: 3
module_count: {min: 4, max: 6}
