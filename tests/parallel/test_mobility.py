"""Mobility: where the Grübler–Kutzbach count is wrong, the rank is right."""

from __future__ import annotations

import math

from acdm.io.robot_file import load_description
from acdm.parallel.mobility import open_chain_mobility
from tests.parallel.helpers import EXAMPLES, make


def _bennett(a: float, b: float, alpha: str, beta: str) -> dict[str, object]:
    """A spatial 4R loop: ground link (b, beta) between axes 4 and 1; leg R1 · R2 through
    link (a, alpha); leg R4 · L5 · R3 · L6 back along (a, alpha) and (b, beta) reversed."""
    return {
        "name": "bennett", "expression": "(R1 · R2 + R4 · L5 · R3 · L6) · L7",
        "branches": {"R1": {"base": {"xyz": [b, 0, 0], "rpy": [beta, 0, 0]}}},
        "modules": {"R1": {"dh": {}}, "R2": {"dh": {"alpha": alpha, "a": a}},
                    "R4": {"dh": {}}, "L5": {"dh": {"alpha": f"-({alpha})", "a": -a}},
                    "R3": {"dh": {}}, "L6": {"dh": {"alpha": f"-({beta})", "a": -b}},
                    "L7": {"dh": {}}},
    }


def test_bennett_linkage_moves_where_the_count_says_it_cannot() -> None:
    # a / sin(alpha) = b / sin(beta): 100·sqrt(3) / sin(60°) = 100 / sin(30°)
    mob = make(_bennett(100 * math.sqrt(3), 100, "pi/3", "pi/6")).mobility()
    assert mob.grubler.space == "spatial" and mob.grubler.mobility == 4 - 6 == -2
    assert mob.rank is not None and mob.rank.mobility == 1 and mob.rank.platform_dof == 1
    assert "special geometry" in mob.note


def test_parallel_cranks_move_where_the_planar_count_says_zero() -> None:
    legs = {"R1": 0, "R4": 150, "R7": 300}
    data = {
        "name": "cranks", "expression": "(R1 · L2 · R3 + R4 · L5 · R6 + R7 · L8 · R9) · L10",
        "branches": {n: {"base": {"xyz": [x, 0, 0]}, "platform": {"xyz": [x, 0, 0]}}
                     for n, x in legs.items()},
        "platform_home": {"xyz": [0, 100, 0]},
        "modules": {**{n: {"dh": {}} for n in ("R1", "R3", "R4", "R6", "R7", "R9")},
                    **{n: {"dh": {"a": 100}} for n in ("L2", "L5", "L8")}, "L10": {"dh": {}}},
    }
    mob = make(data).mobility()
    assert (mob.grubler.space, mob.grubler.mobility) == ("planar", 6 - 3 * 2)
    assert mob.rank is not None and mob.rank.mobility == 1 and mob.rank.platform_dof == 1
    unequal = {**data, "modules": {**data["modules"], "L8": {"dh": {"a": 120}}}}
    mob2 = make(unequal).mobility()
    assert mob2.rank is not None and mob2.rank.mobility == mob2.grubler.mobility == 0


def test_a_coupler_between_two_spherical_joints_spins_idly() -> None:
    # spatial RSSR four-bar: crank R1 (axis z), coupler between two S joints, rocker R10
    # (axis along -y at x = 300); the coupler can spin about its own axis
    sph = {"R3": {"dh": {"alpha": "pi/2"}}, "R4": {"dh": {"alpha": "-pi/2", "theta": "pi/2"}},
           "R5": {"dh": {"alpha": "-pi/2"}}, "R7": {"dh": {}},
           "R8": {"dh": {"alpha": "-pi/2", "theta": "pi/2"}}, "R9": {"dh": {"alpha": "-pi/2"}}}
    data = {
        "name": "rssr",
        "expression": "(R1 · L2 · (R3 × R4 × R5) · L6 · (R7 × R8 × R9) + R10 · L11) · L12",
        "actuated": ["R1"],
        "branches": {"R10": {"base": {"xyz": [300, 0, 0], "rpy": ["pi/2", 0, 0]}}},
        "modules": {"R1": {"dh": {}}, "L2": {"dh": {"a": 100}}, **sph,
                    "L6": {"dh": {"d": 300}}, "R10": {"dh": {}}, "L11": {"dh": {"a": 150}},
                    "L12": {"dh": {}}},
    }
    mob = make(data).mobility()
    assert mob.grubler.mobility == 8 - 6 == 2
    assert mob.rank is not None and mob.rank.mobility == 2
    assert mob.rank.platform_dof == 1 and mob.rank.idle == 1 and mob.rank.locked == 0
    assert "idle" in mob.note


def test_open_chains_count_their_joints() -> None:
    mob = open_chain_mobility(load_description(EXAMPLES / "torso-two-arms.yaml"))
    assert mob.mobility == 7 and mob.grubler.loops == 0 and mob.rank is None
