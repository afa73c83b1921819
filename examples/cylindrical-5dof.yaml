# A cylindrical robot: R1 × D2 is a cylindrical joint (D2 slides along R1's axis),
# then a horizontal displacement joint and a two-axis wrist.
name: cylindrical-5dof
units: {length: mm}
expression: "(R1 × D2_2) · D3 · R4_2 · R5"
modules:
  R1: {type: Type1}
  D2: {type: Linear300}
  D3: {type: Linear300}
  R4: {type: Type2}
  R5: {type: Type3}
