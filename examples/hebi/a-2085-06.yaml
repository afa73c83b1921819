# HEBI A-2085-06, a 6-DoF arm, as HEBI builds it (hrdf/A-2085-06.hrdf and
# urdf/kits/A-2085-06.urdf.xacro of HebiRobotics/hebi_description): three X8 and three
# X5 actuators joined by a heavy bracket, two 0.325 m tubes and two light brackets.
# The base frame is J1's input interface, the tool frame J6's output.
name: A-2085-06
units: {length: m}
catalogs: [hebi-x-series.yaml]
expression: R1 · L2 · R3 · L4 · R5 · L6 · R7 · L8 · R9 · L10 · R11
modules:
  R1:  {type: X8-9}                # J1 base
  L2:  {type: X5HeavyRightOutside} # shoulder bracket
  R3:  {type: X8-16}               # J2 shoulder
  L4:  {type: X5Tube325-pi}        # shoulder to elbow
  R5:  {type: X8-9}                # J3 elbow
  L6:  {type: X5Tube325-pi}        # elbow to wrist 1
  R7:  {type: X5-1}                # J4 wrist 1
  L8:  {type: X5LightRight}        # wrist 2 bracket
  R9:  {type: X5-1}                # J5 wrist 2
  L10: {type: X5LightRight}        # wrist 3 bracket
  R11: {type: X5-1}                # J6 wrist 3
