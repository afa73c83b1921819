"""The 5R arms of the pointing-form tests (tests/ik/closed/test_pointing_forms.py) and
of tools/make_pointing_unions.py, which freezes their numeric unions."""

from __future__ import annotations

import numpy as np

from acdm.ik.context import IKContext
from acdm.robot import Robot
from tests.ik.closed.families import CLASSIC_ROWS
from tests.ik.closed.test_partial import tool_robot

PI = np.pi
H = PI / 2

#: Five R rows (modified D-H, mm) and the tool (mm, rad) of each arm, and its family.
ARMS: dict[str, tuple[list[tuple[float, float, float, float]], dict[str, list[float]],
                      str]] = {
    # UR10 less joint 6: the tool on joint 6's old axis, 100 mm beyond its flange
    "ur10 less joint 6": (CLASSIC_ROWS["ur10"][:5], {"xyz": [0.0, 192.2, 0.0],
                                                     "rpy": [-H, 0.0, 0.0]},
                          "three parallel + two intersecting"),
    # 2 ∥ 3 ∥ 4, the tool axis skew to axis 5 (30 mm off it)
    "three parallel": (CLASSIC_ROWS["ur10"][:5], {"xyz": [30.0, 192.2, 0.0],
                                                  "rpy": [-H, 0.0, 0.0]},
                       "three parallel"),
    # axes 1, 2, 3 through one point (a spherical shoulder), then an elbow and a wrist
    "spherical shoulder": ([(0.0, 0.0, 300.0, 0.0), (-H, 0.0, 0.0, 0.0), (H, 0.0, 0.0, 0.0),
                            (-H, 60.0, 400.0, 0.0), (1.1, 250.0, 80.0, 0.3)],
                           {"xyz": [40.0, 30.0, 120.0], "rpy": [0.4, -0.3, 0.0]},
                           "spherical (from the tool back)"),
    # axes 4 ∩ 5 off the tool axis, the tool axis crossing axis 5 (tests/ik/closed/
    # test_partial.py's 5R with the tool moved 25 mm)
    "offset wrist": ([(0.0, 0.0, 300.0, 0.0), (-H, 0.0, 0.0, 0.0), (0.0, 400.0, 100.0, 0.0),
                      (-H, 30.0, 380.0, 0.0), (H, 0.0, 0.0, 0.0)],
                     {"xyz": [25.0, 90.0, 0.0], "rpy": [-H, 0.0, 0.0]}, "two parallel"),
}


def arm(name: str) -> tuple[Robot, IKContext]:
    rows, tool, _ = ARMS[name]
    robot = tool_robot(name, rows, tool)
    return robot, IKContext(robot.model, np.array([[-PI] * 5, [PI] * 5]))
