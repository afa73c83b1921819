# A 5-DOF arm of the geometric primitive modules (CoBRA module database from
# timor-python, MIT licence: src/acdm/catalog/sets/LICENSE-timor): cylinders, spheres and
# boxes only. Each "Revolute Joint" module is an elbow whose output turns about its
# own length; the "Prismatic Joint" slides 0..60 mm. Base yaw (R2), lift (D3), then
# three turning elbows with links between; at q = 0 the tool is 700 mm up.
name: primitives-5dof
units: {length: mm}
catalogs: [acdm:geometric-primitives]
expression: "L1 · R2 · D3 · R4 · L5 · L6 · R7 · L8 · R9 · L10"
modules:
  L1: {type: Base}
  R2: {type: Revolute Joint}
  D3: {type: Prismatic Joint}
  R4: {type: Revolute Joint}
  L5: {type: I shaped link 0.08-0.08-15}
  L6: {type: L shaped link 0.1-0.08-15}
  R7: {type: Revolute Joint}
  L8: {type: L shaped link 0.1-0.08-30}
  R9: {type: Revolute Joint}
  L10: {type: Demo EEF}
