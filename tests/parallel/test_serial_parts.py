"""Serial parts around the closed sum: a parallel platform carried by a serial arm,
and a tree of two arms on a parallel platform."""

from __future__ import annotations

import numpy as np

from acdm.io.robot_file import load_description
from acdm.robot import Robot
from tests.parallel.helpers import make, raw, robot

LEGS = "R3 · D4 · R5 + R6 · D7 · R8 + R9 · D10 · R11"


def _on_arm() -> dict[str, object]:
    """The 3-RPR of planar-3rpr.yaml mounted on R1 · L2 (catalog modules), renumbered."""
    src = raw("planar-3rpr")
    rename = {"R1": "R3", "R4": "R6", "R7": "R9"}
    dh = {"R": {"dh": {}}, "D": {"dh": {"alpha": "-pi/2"}}, "P": {"dh": {"alpha": "pi/2"}}}
    modules = {"R1": {"type": "Type1"}, "L2": {"type": "Link100"}, "L12": {"dh": {}}}
    for base, d, top in (("R3", "D4", "R5"), ("R6", "D7", "R8"), ("R9", "D10", "R11")):
        modules.update({base: dh["R"], d: dh["D"], top: dh["P"]})
    home = {**src["platform_home"], "xyz": [*src["platform_home"]["xyz"][:2], 393]}
    return {"name": "rpr-on-arm", "expression": f"R1 · L2 · ({LEGS}) · L12",
            "actuated": ["D4", "D7", "D10"],
            "branches": {rename[k]: v for k, v in src["branches"].items()},
            "platform_home": home,  # base frame: on the arm, 393 mm up
            "modules": modules}


def test_platform_rides_on_the_serial_arm() -> None:
    r = make(_on_arm())
    flat = robot("planar-3rpr")
    arm = Robot(load_description({"name": "arm", "expression": "R1 · L2",
                                  "modules": {"R1": {"type": "Type1"}, "L2": {"type": "Link100"}}}))
    lengths = flat.home().q_actuated + np.array([5.0, -3.0, 2.0])
    alone = flat.fkine(lengths, seeds=0)
    for q1 in (0.0, 0.7, -1.9):
        res = r.fkine([q1, *lengths], seeds=0)
        assert res.success
        assert np.abs(res.platform - arm.fkine([q1]) @ alone.platform).max() <= 1e-9
    mob = r.mobility()
    assert mob.grubler.mobility == mob.rank.mobility == 4  # type: ignore[union-attr]
    frames = r.fkine_all(res.q)
    names = [i.name for i in r.instances]
    assert np.abs(frames[names.index("L12") + 1] - res.pose).max() <= 1e-9
    # the carrier's own frame: its output surface belongs to the legs (as in a tree)
    joint = Robot(load_description({"name": "j", "expression": "R1",
                                    "modules": {"R1": {"type": "Type1"}}}))
    assert np.abs(frames[names.index("L2") + 1] - joint.fkine([q1])).max() <= 1e-9


def test_tree_of_two_arms_on_the_platform() -> None:
    data = {**raw("planar-3rpr"), "name": "two-arms",
            "expression": "(R1 · D2 · R3 + R4 · D5 · R6 + R7 · D8 · R9) · L10 · (R11 · L12 "
                          "+ R13 · L14)"}
    data["modules"] = {**data["modules"], "R11": {"dh": {}}, "L12": {"dh": {"a": 80}},
                       "R13": {"dh": {}}, "L14": {"dh": {"a": 60}}}
    r = make(data)
    assert r.end_effectors == ("L12", "L14") and r.dof == 5
    res = r.fkine([*robot("planar-3rpr").home().q_actuated, 0.5, -0.5], seeds=0)
    for ee, (angle, a) in {"L12": (0.5, 80.0), "L14": (-0.5, 60.0)}.items():
        offset = np.array([a * np.cos(angle), a * np.sin(angle), 0.0])
        assert np.abs(res.tool[ee][:3, 3] - (res.platform[:3, :3] @ offset
                                             + res.platform[:3, 3])).max() <= 1e-9
    ik = r.ikine(res.tool["L14"], end_effector="L14", q0=res.q)
    assert ik.success
