"""The results file, the ranked table, the Pareto plot and the robot files."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

import acdm
from acdm.design.enumerate import candidate_from_key
from acdm.design.evaluate import Evaluation, build_robot
from acdm.design.inventory import load_inventory
from acdm.design.pareto import rank
from acdm.design.report import plot_pareto, ranked_rows, ranked_table, template_json, write_robots
from acdm.design.signature import mechanism_signature
from acdm.design.store import Store

KEYS = ["R1_2 * R2_1 | R1=Type2 R2=Type3", "R1_1 * R2_2 * L3_1 | R1=Type3 R2=Type2 L3=Link100",
        "R1_2 * L2_2 * R3_1 | R1=Type2 L2=Link100 R3=Type3"]


def _evaluations() -> list[Evaluation]:
    out = []
    for i, key in enumerate(KEYS):
        c = candidate_from_key(key, i)
        out.append(Evaluation(key=key, index=i, expression=c.expression, types=c.types,
                              modules=c.modules, dof=c.dof, mass=10.0 + i, feasible=i != 1,
                              stage="ok" if i != 1 else "torque",
                              reason="" if i != 1 else "at target 1, joint R1 needs …",
                              manipulability=None if i == 1 else 0.1 * (i + 1),
                              torque_margin=None if i == 1 else 0.3,
                              solutions=((0.1, -0.2),) if i != 1 else (), seconds=0.01))
    return out


def test_store_round_trip_and_wal(tmp_path: Path) -> None:
    db = tmp_path / "r.db"
    es = _evaluations()
    with Store(db) as s:
        s.add_census([(e.index, e.key, f"sig{e.index % 2}") for e in es])
        s.add_results(es[:2])
        s.add_results(es[:1])  # a key stored twice is kept once
        assert s.result_count() == 2 and s.result_count(feasible=True) == 1
        assert s.stage_counts() == {"ok": 1, "torque": 1}
        assert [k for _, k in s.representatives(pending=False)] == KEYS[:2]
        assert s.representatives() == []  # both representatives are evaluated
        assert s.duplicates(KEYS[0]) == [KEYS[2]]
        assert s.conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    with Store(db, readonly=True) as s:
        back = s.results()
        assert all(a.identical(b) for a, b in zip(back, es[:2], strict=True))
        with pytest.raises(sqlite3.OperationalError):
            s.add_results(es[2:])


def test_table_rows_and_plot(tmp_path: Path) -> None:
    ranked = rank(_evaluations(), ["mass", "manipulability"])
    assert [e.index for _, e in ranked] == [0, 2]
    table = ranked_table(ranked, ["mass", "manipulability"])
    lines = table.splitlines()
    assert lines[0].startswith("rank") and "mass (min, kg)" in lines[0]
    assert lines[1].split()[0] == "1" and "R1=Type2" in lines[1]
    rows = ranked_rows(ranked, ["mass"], top=1)
    assert rows == [{"rank": 1, "pareto_layer": 0, "on_front": True,
                     "expression": ranked[0][1].expression, "types": ["Type2", "Type3"],
                     "key": KEYS[0], "objectives": {"mass": 10.0},
                     "solutions": [[0.1, -0.2]]}]
    png = plot_pareto(ranked, ["mass", "manipulability", "modules"], tmp_path / "p.png")
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    assert ranked_table([], ["mass"]) == "no feasible configuration"


def test_robot_files_load_and_are_the_same_robots(tmp_path: Path) -> None:
    inv = load_inventory({"modules": {"Type2": 1, "Type3": 1, "Link100": 1}, "dof": 2,
                          "tool": {"xyz": [0, 0, 50], "rpy": [0, 0, "pi/2"]}})
    ranked = rank(_evaluations(), ["mass"])
    template = __import__("json").loads(template_json(inv.length_unit, inv.tool, []))
    files = write_robots(ranked, tmp_path / "best", 5, template, ["mass"])
    assert [f.name for f in files] == ["design-01.yaml", "design-02.yaml"]
    assert files[0].read_text().startswith("# Written by acdm design: rank 1")
    for f, (_, e) in zip(files, ranked, strict=True):
        robot = acdm.load(f)
        assert robot.name == f.stem
        direct = build_robot(inv, candidate_from_key(e.key))
        assert mechanism_signature(robot) == mechanism_signature(direct)
