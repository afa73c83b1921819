# A mistake: a shipped module set named by a portable name that does not exist (the
# sets are acdm:improv and acdm:geometric-primitives; docs/robot-files.md, Catalogs).
name: unknown-set
units: {length: mm}
catalogs: [acdm:IMPROV]
expression: "L1 · N2"
modules:
  L1: {type: base}
  N2: {type: PB21}
