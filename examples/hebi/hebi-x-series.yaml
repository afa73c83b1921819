# HEBI X-series actuators, brackets and tube links, kinematics only (kind and geometry),
# in metres as HEBI publishes them. The numbers are HEBI's, from HebiRobotics/hebi_description:
# urdf/actuator.xacro (input interface to output: 0.045 m for X8, 0.031 m for X5; the
# joint turns the output about z), urdf/bracket.xacro (OUTPUT_INTERFACE origins) and
# urdf/link.xacro (a tube of extension e and twist t ends at (e, -0.02 sin t,
# 0.02 (1 + cos t)), turned by t about x). Envelopes are approximate boxes (not in
# those files); they are the collision geometry too, so collision checks with them are
# approximate. Masses and ratings are left out (unknown).
units: {length: m}
modules:
  X8-9:  {kind: R, envelope: [0.11, 0.076, 0.045], surfaces: {1: {xyz: [0, 0, 0.045]}}}
  X8-16: {kind: R, envelope: [0.11, 0.076, 0.045], surfaces: {1: {xyz: [0, 0, 0.045]}}}
  X5-1:  {kind: R, envelope: [0.11, 0.076, 0.031], surfaces: {1: {xyz: [0, 0, 0.031]}}}
  X5-4:  {kind: R, envelope: [0.11, 0.076, 0.031], surfaces: {1: {xyz: [0, 0, 0.031]}}}
  X5HeavyRightOutside: {kind: L, envelope: [0.05, 0.08, 0.055],
                        surfaces: {1: {xyz: [0, -0.0375, 0.055], rpy: [pi/2, 0, 0]}}}
  X5LightRight: {kind: L, envelope: [0.05, 0.06, 0.04],
                 surfaces: {1: {xyz: [0, -0.043, 0.04], rpy: [pi/2, 0, 0]}}}
  X5Tube325-pi: {kind: L, envelope: [0.325, 0.04, 0.04],   # extension 0.325 m, twist pi
                 surfaces: {1: {xyz: [0.325, 0, 0], rpy: [pi, 0, 0]}}}
