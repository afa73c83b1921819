"""Modified D-H tables: derivation from any chain (FK agrees), the paper's table back,
degenerate axis layouts, printers."""

from __future__ import annotations

import csv
import io
import itertools
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from acdm.errors import ModelError
from acdm.kinematics import (
    MDH,
    Chain,
    Fixed,
    MDHRow,
    MDHTable,
    Prismatic,
    Revolute,
    derive_mdh,
    fk,
    fk_all,
    pose,
    rotx,
)
from tests.kinematics import paper
from tests.kinematics.strategies import chains, random_q


def _assert_same_fk(a: Chain, b: Chain, q: np.ndarray) -> None:
    Ta, Tb = fk(a, q), fk(b, q)
    assert np.abs(Ta[..., :3, 3] - Tb[..., :3, 3]).max() <= 1e-9  # length unit
    assert np.abs(Ta[..., :3, :3] - Tb[..., :3, :3]).max() <= 1e-9


def _world_axes(chain: Chain) -> list[np.ndarray]:
    """Joint axis directions at q = 0, from fk_all frames (independent of the derivation)."""
    frames = fk_all(chain, np.zeros(chain.dof))
    out = []
    for k in chain.joint_steps:
        step, R = chain.steps[k], frames[k][:3, :3]
        if isinstance(step, MDH):
            out.append((R @ rotx(float(step.alpha))[:3, :3])[:, 2])
        else:
            out.append(R @ np.array([float(v) for v in step.axis]))  # type: ignore[union-attr]
    return out


def _has_nearly_parallel_axes(chain: Chain) -> bool:
    z = _world_axes(chain)
    angles = [np.linalg.norm(np.cross(a, b)) for a, b in itertools.pairwise(z)]
    return any(1e-15 < s < 1e-2 for s in angles)


def _axis_points(chain: Chain) -> list[np.ndarray]:
    """A point on each joint's line at q = 0 (independent of the derivation)."""
    frames = fk_all(chain, np.zeros(chain.dof))
    out = []
    for k in chain.joint_steps:
        step, F = chain.steps[k], frames[k]
        if isinstance(step, MDH):
            out.append((F @ rotx(float(step.alpha)) @ np.array([[1, 0, 0, float(step.a)],
                                                                 [0, 1, 0, 0], [0, 0, 1, 0],
                                                                 [0, 0, 0, 1.0]]))[:3, 3])
        elif isinstance(step, Revolute):
            out.append(F[:3, :3] @ np.array([float(v) for v in step.point]) + F[:3, 3])
        else:
            out.append(F[:3, 3].copy())
    return out


def _has_nearly_coincident_axes(chain: Chain) -> bool:
    """Two consecutive parallel R axes whose lines are apart by a hair (0 < d < 1e-6 of
    the chain's size): the common normal is then numerical noise."""
    z, p = _world_axes(chain), _axis_points(chain)
    kinds = chain.kinds
    scale = max(1.0, max((float(np.linalg.norm(v)) for v in p), default=1.0))
    for i in range(len(z) - 1):
        if kinds[i] != "R" or kinds[i + 1] != "R":
            continue
        if np.linalg.norm(np.cross(z[i], z[i + 1])) > 1e-12:
            continue
        gap = p[i + 1] - p[i]
        d = float(np.linalg.norm(gap - (gap @ z[i]) * z[i]))
        if 0.0 < d < 1e-6 * scale:
            return True
    return False


@settings(max_examples=1000, deadline=None)
@given(chains(), st.integers(0, 2**32 - 1))
def test_derived_table_reproduces_fk(chain: Chain, seed: int) -> None:
    try:
        table = derive_mdh(chain)
    except ModelError as exc:  # only for ill-conditioned chains, and it says why
        if "nearly but not exactly parallel" in str(exc):
            assert _has_nearly_parallel_axes(chain)
        else:  # parallel axes a hair apart: FK off by more than 1e-12 of the size
            assert "numerically ill-conditioned" in str(exc)
            assert _has_nearly_coincident_axes(chain)
        return
    assert len(table.rows) == chain.dof
    assert tuple(r.kind for r in table.rows) == chain.kinds
    assert table.rows[0].alpha == 0.0 and table.rows[0].a == 0.0
    _assert_same_fk(table.to_chain(), chain, random_q(chain, seed, 16))
    again = derive_mdh(table.to_chain())  # a table's own chain gives the table back
    _assert_same_fk(again.to_chain(), chain, random_q(chain, seed, 4))
    if _has_nearly_parallel_axes(chain):
        return  # tolerance decisions may then pick another, equally valid, table
    for r1, r2 in zip(again.rows, table.rows, strict=True):
        assert np.allclose([r1.alpha, r1.theta], [r2.alpha, r2.theta], rtol=0, atol=1e-9)
        assert np.allclose([r1.a, r1.d], [r2.a, r2.d], rtol=1e-12, atol=1e-9)


def test_paper_table_comes_back() -> None:
    table = derive_mdh(paper.chain())
    expected = [MDHRow(float(al), float(a), float(th), float(d), "R")
                for al, a, th, d in paper.table2()]
    assert list(table.rows) == expected
    assert np.array_equal(table.base, np.eye(4)) and np.array_equal(table.tool, np.eye(4))
    _assert_same_fk(table.to_chain(), paper.chain(), random_q(paper.chain(), 7, 100))


def test_paper_robot_from_geometry() -> None:
    """The same robot written as fixed poses and revolute joints about local z."""
    steps: list[object] = []
    for al, a, th, d in paper.table2():
        steps += [Fixed(xyz=(a, 0, 0), rpy=(al, 0, 0)), Revolute(),
                  Fixed(xyz=(0, 0, d), rpy=(0, 0, th))]
    chain = Chain(tuple(steps))  # type: ignore[arg-type]
    table = derive_mdh(chain)
    _assert_same_fk(table.to_chain(), chain, random_q(chain, 8, 100))
    _assert_same_fk(chain, paper.chain(), random_q(chain, 9, 100))
    assert [abs(r.alpha) for r in table.rows] == [abs(float(v[0])) for v in paper.table2()]
    assert [r.a for r in table.rows] == [float(v[1]) for v in paper.table2()]


def test_frame_zero_coincides_with_frame_one() -> None:
    """Joint 1 not along the base z: base takes the offset, alpha_0 = a_0 = theta_1 = d_1 = 0."""
    chain = Chain((Fixed(xyz=(10, 20, 30)), Revolute(axis=(1, 0, 0)), Fixed(xyz=(0, 0, 50)),
                   Revolute(axis=(1, 0, 0))))
    table = derive_mdh(chain)
    assert (table.rows[0].alpha, table.rows[0].a, table.rows[0].theta, table.rows[0].d) == (
        0.0, 0.0, 0.0, 0.0)
    assert table.rows[1].alpha == 0.0 and table.rows[1].a == 50.0  # parallel axes
    assert np.allclose(table.base[:3, 3], [10, 20, 30])
    assert np.allclose(table.base[:3, 2], [1, 0, 0])


@pytest.mark.parametrize(("chain", "rows"), [
    # coincident axes: alpha = a = 0, theta = d = 0
    (Chain((Revolute(), Fixed(xyz=(0, 0, 100)), Revolute())), [(0, 0, 0, 0), (0, 0, 0, 100)]),
    # antiparallel coincident axes
    (Chain((Revolute(), Fixed(rpy=(math.pi, 0, 0)), Revolute())),
     [(0, 0, 0, 0), (math.pi, 0, 0, 0)]),
    # skew perpendicular axes 100 apart
    (Chain((Revolute(), Fixed(xyz=(100, 0, 0)), Revolute(axis=(0, 1, 0)))),
     [(0, 0, 0, 0), (-math.pi / 2, 100, 0, 0)]),
    # prismatic along z after a revolute about z: coincident lines
    (Chain((Revolute(), Fixed(xyz=(0, 0, 5)), Prismatic())), [(0, 0, 0, 0), (0, 0, 0, 5)]),
    # a single joint
    (Chain((Fixed(xyz=(0, 0, 7)), Prismatic(axis=(0, 0, 1)))), [(0, 0, 0, 7)]),
])
def test_degenerate_layouts(chain: Chain, rows: list[tuple[float, ...]]) -> None:
    table = derive_mdh(chain)
    got = [(r.alpha, r.a, r.theta, r.d) for r in table.rows]
    assert np.allclose(got, rows, rtol=0, atol=1e-12)
    _assert_same_fk(table.to_chain(), chain, random_q(chain, 3, 32))


def test_no_joints() -> None:
    chain = Chain((Fixed(xyz=(1, 2, 3), rpy=(0.1, 0, 0)),))
    table = derive_mdh(chain)
    assert table.rows == () and np.allclose(table.tool, pose((1, 2, 3), (0.1, 0, 0)))
    _assert_same_fk(table.to_chain(), chain, np.zeros((1, 0)))


@pytest.mark.parametrize("eps", [1e-14, 1e-11, 1e-9, 1e-6, 1e-3])
def test_nearly_parallel_axes_never_silently_wrong(eps: float) -> None:
    chain = Chain((Revolute(), Fixed(xyz=(300, 0, 0), rpy=(eps, 0, 0)), Revolute(),
                   Fixed(xyz=(200, 0, 0))))
    try:
        table = derive_mdh(chain)
    except ModelError as exc:
        assert "nearly but not exactly parallel" in str(exc)
        return
    _assert_same_fk(table.to_chain(), chain, random_q(chain, 4, 64))


def test_table_validation_and_equality() -> None:
    with pytest.raises(ModelError, match=r"MDHTable\.base"):
        MDHTable((), np.ones((4, 4)), np.eye(4))
    with pytest.raises(ModelError, match=r"MDHRow\.kind"):
        MDHRow(0, 0, 0, 0, "X")  # type: ignore[arg-type]
    with pytest.raises(ModelError, match=r"MDHRow\.d must be finite"):
        MDHRow(0, 0, 0, math.inf)
    t1, t2 = derive_mdh(paper.chain()), derive_mdh(paper.chain())
    assert t1 == t2 and hash(t1) == hash(t2) and t1 != MDHTable((), np.eye(4), np.eye(4))
    assert not t1.base.flags.writeable


def _geometric_table() -> MDHTable:
    chain = Chain((Fixed(xyz=(1, 2, 3)), Revolute(axis=(0, 1, 0)), Fixed(xyz=(0.5, 0, 0)),
                   Prismatic(axis=(0.6, 0.8, 0)), Fixed(xyz=(0, 0, 10))))
    return derive_mdh(chain, length_unit="m")


def test_json_round_trip() -> None:
    for table in (derive_mdh(paper.chain()), _geometric_table()):
        data = json.loads(table.to_json())
        assert data["length_unit"] == table.length_unit and data["angle_unit"] == "rad"
        back = MDHTable(tuple(MDHRow(r["alpha"], r["a"], r["theta"], r["d"], r["joint"])
                              for r in data["rows"]), np.array(data["base"]),
                        np.array(data["tool"]), data["length_unit"])
        assert back == table


def test_csv_has_full_precision() -> None:
    table = _geometric_table()
    rows = list(csv.DictReader(io.StringIO(table.to_csv())))
    assert list(rows[0]) == ["i", "joint", "alpha_prev_rad", "a_prev_m", "d_m", "theta_rad"]
    assert [float(r["alpha_prev_rad"]) for r in rows] == [r.alpha for r in table.rows]
    assert [float(r["d_m"]) for r in rows] == [r.d for r in table.rows]


def test_human_formats() -> None:
    table = derive_mdh(paper.chain())
    text = table.to_text()
    assert text.splitlines()[3].split() == ["3", "R", "pi", "254", "0", "pi/2"]  # a, d, theta
    assert "base (frame 0 in the base frame): identity" in text
    md = table.to_markdown().splitlines()
    assert md[0].startswith("| i | joint |") and md[1].count("---") == 6
    assert md[2 + 5] == "| 6 | R | -pi/2 | 0 | 251 | 0 |"
    tex = table.to_latex()
    assert r"2 & R & $\frac{\pi}{2}$ & $0$ & $0$ & $\frac{\pi}{2}$ \\" in tex
    assert tex.startswith(r"\begin{tabular}") and tex.rstrip().endswith(r"\end{tabular}")
    geo = _geometric_table().to_text()
    assert "(m)" in geo and "tool (tool frame in frame n):" in geo
