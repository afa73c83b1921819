# Design search over a CoBRA module database: the IMPROV modules (TUM; from
# timor-python, MIT licence: src/acdm/catalog/sets/LICENSE-timor). 'count: 1' puts every
# module type of the database in the inventory once; 'modules' overrides that per type.
# Each PowerBall (PB21 ... PB24) is one module with two joints (a term N in the
# expressions); joins are enumerated only where the connectors fit (the eef links end
# a chain: nothing takes their connector).
name: improv-modules
units: {length: mm}
catalogs: [acdm:improv]
count: 1                     # every module type of the database, once
modules:
  L5: 0                      # its inertia is not physical (a warning, used as given);
                             # left out here to keep the example small
  PB24: 0                    # a twin of PB21 and PB22, and the angled brackets L8 and
  L8: 0                      # L9: left out to keep the example small
  L9: 0
base: base                   # the base plate first
dof: 4                       # two PowerBalls
module_count: 5
