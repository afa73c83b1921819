# A SCARA-like arm: two vertical rotary joints, a vertical displacement joint, a roll.
# Links turn the chain: L5's side surface 4 faces up, R2's side surface 4 points
# outwards, L6's side surface 2 faces down.
name: scara-4dof
units: {length: mm}
expression: "R1_2 · L5_4 · R2_4 · L6_2 · D3 · R4"
modules:
  R1: {type: Type1}
  L5: {type: Link100}
  R2: {type: Type2}
  L6: {type: Link100}
  D3: {type: Linear150}
  R4: {type: Type3}
