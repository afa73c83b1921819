"""The kinematic signature merges only robots that are the same mechanism."""

from __future__ import annotations

from collections import defaultdict
from pathlib import Path

import numpy as np
import pytest

import acdm
from acdm.design.evaluate import build_robot
from acdm.design.inventory import load_inventory, surface_classes
from acdm.design.signature import canonical_q, mechanism_signature
from acdm.dynamics.bodies import Payload
from acdm.errors import NotSupportedError
from tests.design.helpers import SMALL, brute_force, small_inventory

CATALOG = """
units: {length: mm}
modules:
  Heavy3:              # Type3's geometry, twice its mass
    kind: R
    envelope: [90, 90, 181]
    layout: box
    mass: 11.0
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [-2*pi, 2*pi], max_speed: 80 rpm,
            rated_torque: 100, peak_torque: 420}
  Limited3:            # Type3 with a range of less than a turn
    kind: R
    envelope: [90, 90, 181]
    layout: box
    mass: 5.5
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [-170 deg, 170 deg],
            max_speed: 80 rpm, rated_torque: 100, peak_torque: 420}
  Offset3:             # Type3 with its centre of mass off the axis
    kind: R
    envelope: [90, 90, 181]
    layout: box
    mass: 5.5
    com: [20, 0, 90]
    joint: {axis: [0, 0, 1], point: [0, 0, 0], range: [-2*pi, 2*pi], max_speed: 80 rpm,
            rated_torque: 100, peak_torque: 420}
"""


def _robot(expression: str, types: dict[str, str], catalog: Path | None = None,
           tool: list[float] | None = None) -> acdm.Robot:
    data: dict[str, object] = {"name": "r", "expression": expression,
                               "modules": {k: {"type": v} for k, v in types.items()}}
    if catalog is not None:
        data["catalogs"] = [str(catalog)]
    if tool is not None:
        data["tool"] = {"xyz": tool}
    return acdm.load(data)


@pytest.fixture(scope="module")
def catalog(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("cat") / "cat.yaml"
    path.write_text(CATALOG, "utf-8")
    return path


def _check_same_mechanism(a: acdm.Robot, b: acdm.Robot, rng: np.random.Generator) -> None:
    """``a`` at ``canonical_q(a) + q`` is ``b`` at ``canonical_q(b) + q``: tool pose,
    module junctions, gravity torques with a payload."""
    qa, qb = canonical_q(a), canonical_q(b)
    q = rng.uniform(-np.pi, np.pi, (6, a.dof))
    for k, lim in enumerate(a.limits):
        if lim.kind == "D":
            q[:, k] = rng.uniform(lim.lower, lim.upper, 6)
            qa[k] = qb[k] = 0.0
    scale = 1000.0
    assert np.allclose(a.fkine(qa + q), b.fkine(qb + q), atol=1e-9 * scale)
    ja, jb = a.fkine_all(qa + q)[..., :3, 3], b.fkine_all(qb + q)[..., :3, 3]
    assert np.allclose(ja, jb, atol=1e-9 * scale)
    load = Payload(3.0, (0, 0, 20))
    assert np.allclose(a.gravload(qa + q, payload=load), b.gravload(qb + q, payload=load),
                       atol=1e-9)


@pytest.mark.parametrize("name", sorted(SMALL))
def test_equal_signatures_are_the_same_mechanism(name: str) -> None:
    inv = small_inventory(name)
    groups: dict[str, list[acdm.Robot]] = defaultdict(list)
    for c in brute_force(inv):
        robot = build_robot(inv, c)
        groups[mechanism_signature(robot)].append(robot)
    rng = np.random.default_rng(7)
    merged = [g for g in groups.values() if len(g) > 1]
    assert merged, "expected some symmetric assemblies"
    for group in merged[:12]:
        for other in group[1:3]:
            _check_same_mechanism(group[0], other, rng)


def test_symmetric_lateral_surfaces_merge() -> None:
    types = {"R1": "Type2", "R2": "Type3"}
    sigs = {mechanism_signature(_robot(f"R1_{s} * R2_1", types)) for s in (2, 3, 4, 5)}
    assert len(sigs) == 1
    assert mechanism_signature(_robot("R1_1 * R2_1", types)) not in sigs


def test_link_on_a_joint_axis_merges_its_lateral_surfaces() -> None:
    types = {"R1": "Type2", "L2": "Link100", "R3": "Type3"}
    sigs = {mechanism_signature(_robot(f"R1_1 * L2_{s} * R3_1", types)) for s in (2, 3, 4, 5)}
    assert len(sigs) == 1
    lateral = {mechanism_signature(_robot(f"R1_2 * L2_{s} * R3_1", types)) for s in (2, 3, 4)}
    assert len(lateral) == 3  # the link's axis is not the joint's: different robots


def test_what_makes_robots_differ(catalog: Path) -> None:
    base = mechanism_signature(_robot("R1_2 * R2_1", {"R1": "Type2", "R2": "Type3"}))
    heavier = mechanism_signature(_robot("R1_2 * R2_1", {"R1": "Type2", "R2": "Heavy3"},
                                         catalog))
    tool = mechanism_signature(_robot("R1_2 * R2_1", {"R1": "Type2", "R2": "Type3"},
                                      tool=[0, 0, 10]))
    assert len({base, heavier, tool}) == 3
    limited = {mechanism_signature(_robot(f"R1_{s} * R2_1", {"R1": "Limited3", "R2": "Type3"},
                                          catalog)) for s in (2, 3)}
    assert len(limited) == 2  # less than a turn: the offset matters
    offset = {mechanism_signature(_robot(f"R1_{s} * R2_1", {"R1": "Offset3", "R2": "Type3"},
                                         catalog)) for s in (2, 3)}
    assert len(offset) == 2  # the centre of mass turns with the joint, the arm does not


def test_surface_classes_follow_the_same_rules(catalog: Path) -> None:
    inv = load_inventory({"catalogs": [str(catalog)],
                          "modules": {"Type3": 1, "Limited3": 1, "Offset3": 1, "Link100": 1},
                          "dof": 3})
    classes = {s.type: s.classes for s in inv.stock}
    assert classes["Type3"] == ((1,), (2, 3, 4, 5))
    for name in ("Limited3", "Offset3", "Link100"):
        assert classes[name] == ((1,), (2,), (3,), (4,), (5,))
    assert surface_classes(acdm.catalog.builtin_catalog()["Linear150"], (1, 2, 3)) == (
        (1,), (2,), (3,))


def test_trees_are_not_supported() -> None:
    tree = acdm.load({"name": "t", "expression": "R1_1 * (R2_1 + R3_1)",
                      "modules": {"R1": {"type": "Type1"}, "R2": {"type": "Type3"},
                                  "R3": {"type": "Type3"}}, "attach": {"R3": 2}})
    with pytest.raises(NotSupportedError, match="serial"):
        mechanism_signature(tree)


@pytest.mark.parametrize("spec", [*SMALL.values(), "examples/design-inventory.yaml"],
                         ids=[*SMALL, "readme-example"])
def test_batched_signatures_are_the_reference(spec: object) -> None:
    """The census's batched signatures (acdm.design.signature.signatures) equal the
    reference's (features_signature, one chain at a time) on every candidate of the small
    inventories, with every surface, and on a third of the README example's."""
    from itertools import islice

    from acdm.design.enumerate import enumerate_candidates
    from acdm.design.numeric import numeric_kit
    from acdm.design.signature import features_signature, signatures

    inv = load_inventory(spec)  # type: ignore[arg-type]
    kit = numeric_kit(inv)
    assert kit is not None
    readme = isinstance(spec, str)
    chosen = (islice(enumerate_candidates(inv), 0, None, 3) if readme
              else enumerate_candidates(inv, prune=False))
    data = [kit.features(c) for c in chosen]
    got = signatures(data)
    assert got == [features_signature(d) for d in data]
    assert len(set(got)) > 1
