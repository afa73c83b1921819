# A robot file with a mistake, for the docs: D2 is a displacement joint bound to a rotary type.
name: bad
expression: R1 · D2
modules:
  R1: {type: Type1}
  D2: {type: Type1}
