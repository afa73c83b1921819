"""Parallel mechanisms in the design search: the deduplicated stream against a brute
force on small inventories, the cyclic symmetry on the assembled robots, keys, the
inventory's errors, and the evaluation."""

from __future__ import annotations

import itertools
import re
from collections import Counter
from functools import cache

import numpy as np
import pytest

import acdm
from acdm.algebra import Kind, Term, cross, serial, to_ascii
from acdm.design.inventory import load_inventory
from acdm.design.parallel_families import (
    ParallelCandidate,
    count_parallel,
    enumerate_parallel,
    parallel_from_key,
)
from acdm.design.space import count, from_key, stream
from acdm.errors import FileError
from acdm.io.robot_file import load_description
from acdm.kinematics.transforms import pose
from acdm.reconfig.signature import mechanism_signature
from acdm.robot import Robot

MOUNTS = {"base_radius": 400, "platform_radius": 120}


def _inventory(modules: dict[str, object], **parallel: object) -> object:
    return load_inventory({"modules": modules, "parallel": {**MOUNTS, **parallel}})


# ---- the brute force: every ordered assembly, every surface, written naively ----------

def _groupings(parts: tuple[tuple[str, str, int], ...], sizes: tuple[int, ...]):
    """Every way to cut a module sequence into × groups (sizes) of rotary modules."""
    if not parts:
        yield ()
        return
    for size in sizes:
        head = parts[:size]
        if len(head) < size or (size > 1 and any(p[1] != "R" for p in head)):
            continue
        for rest in _groupings(parts[size:], sizes):
            yield (head, *rest)


def _brute_force(inv) -> list[tuple]:
    """Every assembly: for each leg count, every ordered tuple of legs (every type and
    surface at every position, every grouping) that shares a pattern and fits the stock."""
    spec = inv.parallel
    items = [(s.type, s.kind, c) for s in inv.stock for c in s.surfaces]
    stock = {s.type: s.count for s in inv.stock}
    out = []
    for k in spec.legs:
        legs = []
        for n in range(spec.leg_modules[0], spec.leg_modules[1] + 1):
            for parts in itertools.product(items, repeat=n):
                if any(c > stock[t] for t, c in Counter(p[0] for p in parts).items()):
                    continue
                for groups in _groupings(parts, (1, *spec.cross)):
                    joints = [i for i, p in enumerate(parts) if p[1] != "L"]
                    ds = [i for i in joints if parts[i][1] == "D"]
                    act = (ds[0] if ds else None) if spec.actuated == "D" else (
                        joints[0] if joints else None)
                    if act is not None:
                        legs.append((groups, act))
        for assembly in itertools.product(legs, repeat=k):
            pattern = {(tuple(tuple(p[1] for p in g) for g in leg), act)
                       for leg, act in assembly}
            use = Counter(p[0] for leg, _ in assembly for g in leg for p in g)
            if spec.platform is not None:
                use[spec.platform] += 1
            if len(pattern) != 1 or any(c > stock[t] for t, c in use.items()):
                continue
            if spec.identical_legs and len(set(assembly)) > 1:
                continue
            for arm in _naive_arms(inv, use):
                dof = k + sum(1 for p in arm if p[1] != "L")
                modules = sum(use.values()) + len(arm)
                if inv.dof[0] <= dof <= inv.dof[1] \
                        and inv.modules[0] <= modules <= inv.modules[1]:
                    out.append((tuple(leg for leg, _ in assembly), arm))
    return out


def _naive_arms(inv, used: Counter):
    """Every arm from the stock left after ``used``: every type and surface, the last
    module on its default surface (the tool's)."""
    lo, hi = inv.parallel.arm_modules
    for n in range(lo, hi + 1):
        if n == 0:
            yield ()
            continue
        items = [(s.type, s.kind, c) for s in inv.stock for c in s.surfaces]
        for arm in itertools.product(items, repeat=n):
            last = inv.stock[inv.index(arm[-1][0])]
            if arm[-1][2] != last.default_surface:
                continue
            use = used + Counter(p[0] for p in arm)
            if all(c <= inv.stock[inv.index(t)].count for t, c in use.items()):
                yield arm


@cache
def _arm_signature(arm: tuple) -> str:
    if not arm:
        return ""
    return _leg_signature(tuple((p,) for p in arm))


@cache
def _leg_signature(leg: tuple) -> str:
    """The serial kinematic signature of one leg, built as a serial robot whose tool is
    its end frame (the leg's last surface)."""
    terms, modules, i = [], {}, 0
    for g in leg:
        members = []
        for t, kind, code in g:
            i += 1
            members.append(Term(Kind(kind), i, code))
            modules[f"{kind}{i}"] = {"type": t}
        terms.append(cross(*members))
    robot = Robot(load_description({"name": "leg", "units": {"length": "mm"},
                                    "expression": to_ascii(serial(*terms)),
                                    "modules": modules}))
    kinds = tuple(tuple(p[1] for p in g) for g in leg)
    return f"{kinds}:{mechanism_signature(robot)}"


def _mechanism(legs: tuple, arm: tuple, cyclic: bool) -> tuple:
    """The class of an assembly: its legs' signatures in slot order (the least over the
    cyclic shifts when the arrangement is regular and the platform bare) and its arm's
    serial signature."""
    sigs = tuple(_leg_signature(leg) for leg in legs)
    if cyclic and not arm:
        sigs = min(sigs[r:] + sigs[:r] for r in range(len(sigs)))
    return sigs, _arm_signature(arm)


def _check_against_brute_force(inv) -> None:
    cyclic = inv.parallel.base_angles is None
    found = [_mechanism(c.legs, c.arm, cyclic) for c in enumerate_parallel(inv)]
    everything = _brute_force(inv)
    classes = {_mechanism(legs, arm, cyclic) for legs, arm in everything}
    assert len(found) == len(set(found)), "the stream holds the same mechanism twice"
    assert set(found) == classes, "the stream misses mechanisms the brute force has"
    assert count_parallel(inv) == len(found)
    assert count_parallel(inv, prune=False) == len(everything)


def test_regular_three_legs_against_brute_force():
    # Type3's surfaces 2 and 4 are one symmetry class; two rotary types; mixed legs on
    # a regular arrangement (cyclic classes)
    inv = _inventory({"Type3": {"count": 4, "surfaces": [1, 2, 4]},
                      "Type2": {"count": 2, "surfaces": [2]},
                      "Linear150": {"count": 3, "surfaces": [1]}},
                     legs=3, leg_modules=2)
    assert count_parallel(inv) < count_parallel(inv, prune=False)
    _check_against_brute_force(inv)


def test_explicit_angles_and_two_leg_counts_against_brute_force():
    inv = _inventory({"Type3": {"count": 3, "surfaces": [1, 2, 4]},
                      "Linear150": {"count": 3, "surfaces": [1, 2]}},
                     legs=3, leg_modules=2, base_angles=[0, "100 deg", "250 deg"],
                     platform_angles=[0, "2*pi/3", "4*pi/3"])
    _check_against_brute_force(inv)
    inv = _inventory({"Type3": {"count": 4, "surfaces": [1, 2]},
                      "Linear150": {"count": 4, "surfaces": [2]}},
                     legs=[2, 4], leg_modules={"min": 1, "max": 2}, actuated="first")
    _check_against_brute_force(inv)


def test_universal_joints_against_brute_force():
    # legs R·R·D or (R × R)·D: the grouping is part of the pattern
    inv = _inventory({"Type3": {"count": 6, "surfaces": [1, 2]},
                      "Linear150": {"count": 3, "surfaces": [1]}},
                     legs=3, leg_modules=3, cross=[2])
    kinds = {tuple(len(g) for g in c.legs[0]) for c in enumerate_parallel(inv)}
    assert (2, 1) in kinds and (1, 1, 1) in kinds
    _check_against_brute_force(inv)


def test_arms_and_a_platform_module_against_brute_force():
    # legs R·D / D·R on a Link100, arms of 0 to 2 modules from what the legs leave
    inv = load_inventory({"modules": {"Type3": {"count": 4, "surfaces": [1, 2, 4]},
                                      "Type2": {"count": 1, "surfaces": [1, 2]},
                                      "Linear150": {"count": 3, "surfaces": [1]},
                                      "Link100": {"count": 2, "surfaces": [1, 2]}},
                          "dof": {"min": 3, "max": 5},
                          "parallel": {**MOUNTS, "legs": 3, "leg_modules": 2,
                                       "platform": "Link100",
                                       "arm_modules": {"min": 0, "max": 2}}})
    arms = Counter(len(c.arm) for c in enumerate_parallel(inv))
    assert arms[0] and arms[1] and arms[2]
    _check_against_brute_force(inv)


def test_identical_legs_against_brute_force():
    inv = _inventory({"Type3": {"count": 6, "surfaces": [1, 2, 4]},
                      "Linear150": {"count": 3, "surfaces": [1, 2]}},
                     legs=3, leg_modules=2, identical_legs=True)
    assert all(len(set(c.legs)) == 1 for c in enumerate_parallel(inv))
    _check_against_brute_force(inv)


def _planar(inv_extra: dict[str, object] | None = None):
    return load_inventory("examples/design-parallel-inventory.yaml")


def test_cyclic_shift_is_the_same_mechanism_turned():
    """Arrangements merged by the cyclic rule are one mechanism turned by 2π/3: at any
    joint values and platform pose (assembled or not), the turned arrangement with the
    legs' joint values shifted by one slot and the platform turned by −2π/3 (about the
    base z and its own) has the same
    loop-closure errors, leg by leg — so the same assemblies, turned."""
    from acdm.parallel.constraints import loop_equations

    inv = _planar()
    a = ((("Type3", "R", 2),), (("Linear300", "D", 2),), (("Type3", "R", 1),))
    b = ((("Type3", "R", 1),), (("Linear300", "D", 2),), (("Type3", "R", 2),))
    every = list(enumerate_parallel(inv, dedup=False))
    first = next(c for c in every if c.legs == (a, a, b))
    shifted = next(c for c in every if c.legs == (a, b, a))  # slot j holds first's j + 1
    listed = [c.legs for c in enumerate_parallel(inv)]
    assert sum(r in listed for r in ((a, a, b), (a, b, a), (b, a, a))) == 1  # one kept
    r1, r2 = acdm.load(first.robot_mapping()), acdm.load(shifted.robot_mapping())
    rng = np.random.default_rng(3)
    turn = pose([0, 0, 0], [0, 0, -2 * np.pi / 3])
    for _ in range(5):
        q1 = dict(zip(r1.joint_names, rng.uniform(-2, 2, 9), strict=True))
        q2 = {n2: q1[first.names[(i + 3) % 9]]
              for i, n2 in enumerate(shifted.names[:9])}
        X1 = pose(rng.uniform(-50, 50, 3), rng.uniform(-1, 1, 3))
        e1 = loop_equations(r1.mechanism.model, np.array([q1[n] for n in r1.joint_names]),
                            X1[None])
        e2 = loop_equations(r2.mechanism.model, np.array([q2[n] for n in r2.joint_names]),
                            (turn @ X1 @ np.linalg.inv(turn))[None])
        norms = [sorted(np.round(np.linalg.norm(e.residual.reshape(-1, 2, 3), axis=2), 6)
                        .tolist()) for e in (e1, e2)]
        assert norms[0] == norms[1] and max(norms[0])[0] > 1  # not trivially closed
    # and a different order (not a rotation of it) is a different mechanism
    assert [c.legs for c in every].count((a, a, b)) == 1


def test_keys_round_trip_and_space_dispatch():
    inv = _planar()
    assert count(inv) == 72
    for c in itertools.islice(stream(inv), 0, 72, 7):
        assert isinstance(c, ParallelCandidate)
        assert from_key(c.key, c.index) == c == parallel_from_key(c.key, c.index)


def test_arm_on_the_platform():
    inv = load_inventory({"modules": {"Type3": {"count": 7, "surfaces": [1]},
                                      "Linear150": {"count": 3, "surfaces": [1]}},
                          "dof": {"min": 3, "max": 4},
                          "parallel": {**MOUNTS, "legs": 3, "leg_modules": 2,
                                       "arm_modules": {"min": 0, "max": 1}}})
    cands = list(enumerate_parallel(inv))
    arms = Counter(len(c.arm) for c in cands)
    assert arms[0] == 2 and arms[1] == 2  # R·D or D·R legs, with or without an R arm
    c = next(c for c in cands if c.arm)
    assert c.expression.endswith("* L7 * R8_1") and c.actuated[-1] == "R8"
    robot = acdm.load(c.robot_mapping())
    assert robot.dof == 4 and set(robot.actuated) == set(c.actuated)


@pytest.mark.parametrize(("parallel", "where", "words"), [
    ({"legs": 1, "leg_modules": 2}, "parallel.legs", "between 2 and 8"),
    ({"legs": 3, "leg_modules": 2, "platform": "Plate"}, "parallel.platform",
     "neither 'frame' nor a module type"),
    ({"legs": 3, "leg_modules": 2, "base_angles": [0, 1]}, "parallel.base_angles",
     "one per leg"),
    ({"legs": 3, "leg_modules": 2, "actuated": "middle"}, "parallel.actuated", ""),
    ({"legs": 3, "leg_modules": 2, "platform": "Type3"}, "parallel.platform",
     "is a joint module"),
    ({"legs": 3, "leg_modules": 2, "platform": "{dh: {a: 5}}"}, "parallel.platform.dh",
     "no D-H parameters"),
])
def test_inventory_errors(parallel, where, words):
    text = ("modules: {Type3: 3, Linear150: 3}\nparallel:\n  base_radius: 400\n"
            "  platform_radius: 100\n" + "".join(f"  {k}: {v!r}\n".replace("'", "")
                                                 for k, v in parallel.items()))
    with pytest.raises(FileError) as info:
        load_inventory(text)
    message = str(info.value)
    assert where in message and words in message
    assert re.search(r"^<string>:\d+:\d+: ", message)  # the line and column


def test_actuated_d_needs_a_prismatic_module_and_dh_frame_platform():
    with pytest.raises(FileError, match="no prismatic"):
        load_inventory({"modules": {"Type3": 6},
                        "parallel": {**MOUNTS, "legs": 3, "leg_modules": 2}})
    inv = load_inventory({"modules": {"Type3": 6},
                          "parallel": {**MOUNTS, "legs": 3, "leg_modules": 2,
                                       "actuated": "first", "platform": {"dh": {}}}})
    assert inv.parallel.platform is None and count_parallel(inv) > 0
