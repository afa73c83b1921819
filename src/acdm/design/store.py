"""The results file of a design search: SQLite in WAL mode, written as results arrive.

Tables:

- ``meta``: what the file belongs to (the problem's hash, inventory and task names,
  the size of the space) and how far the run got;
- ``census``: one row per enumerated candidate (index, key, kinematic signature);
  the representative of a mechanism is the candidate of lowest index with its
  signature;
- ``results``: one row per evaluated representative, keyed by the canonical key.

Every batch is one transaction, so a process killed at any moment (``kill -9``)
leaves every batch it had stored, and a resumed run skips exactly those.

>>> import tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "r.db")
>>> with Store(path) as s:
...     s.add_census([(0, "R1_1 | R1=Type1", "aa"), (1, "R1_2 | R1=Type1", "aa")])
...     s.census_count(), s.distinct_count(), [k for _, k in s.representatives()]
(2, 1, ['R1_1 | R1=Type1'])
"""

from __future__ import annotations

import contextlib
import json
import os
import sqlite3
from collections.abc import Iterable, Iterator, Sequence
from types import TracebackType
from typing import Any

from acdm.design.evaluate import Evaluation

__all__ = ["Store", "remove_store"]

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS census (
    idx INTEGER PRIMARY KEY, key TEXT NOT NULL UNIQUE, signature TEXT NOT NULL);
CREATE INDEX IF NOT EXISTS census_signature ON census (signature, idx);
CREATE TABLE IF NOT EXISTS results (
    key TEXT PRIMARY KEY, idx INTEGER NOT NULL, expression TEXT NOT NULL,
    types TEXT NOT NULL, modules INTEGER NOT NULL, dof INTEGER NOT NULL,
    mass REAL NOT NULL, feasible INTEGER NOT NULL, stage TEXT NOT NULL,
    reason TEXT NOT NULL, manipulability REAL, torque_margin REAL,
    solutions TEXT NOT NULL, seconds REAL NOT NULL, changes REAL, cycle_time REAL,
    energy REAL);
CREATE INDEX IF NOT EXISTS results_feasible ON results (feasible, idx);
"""

_COLUMNS = ("key", "idx", "expression", "types", "modules", "dof", "mass", "feasible",
            "stage", "reason", "manipulability", "torque_margin", "solutions", "seconds",
            "changes", "cycle_time", "energy")

#: Columns added after the first version (a file without them gets them, empty).
_ADDED = ("changes", "cycle_time", "energy")


def _row(e: Evaluation) -> tuple[object, ...]:
    return (e.key, e.index, e.expression, json.dumps(list(e.types)), e.modules, e.dof,
            e.mass, int(e.feasible), e.stage, e.reason, e.manipulability, e.torque_margin,
            json.dumps([list(q) for q in e.solutions]), e.seconds, e.changes, e.cycle_time,
            e.energy)


def _evaluation(row: Sequence[Any]) -> Evaluation:
    d = dict(zip(_COLUMNS, row, strict=True))
    return Evaluation(
        key=str(d["key"]), index=int(d["idx"]), expression=str(d["expression"]),
        types=tuple(json.loads(d["types"])), modules=int(d["modules"]), dof=int(d["dof"]),
        mass=float(d["mass"]), feasible=bool(d["feasible"]), stage=str(d["stage"]),
        reason=str(d["reason"]),
        manipulability=None if d["manipulability"] is None else float(d["manipulability"]),
        torque_margin=None if d["torque_margin"] is None else float(d["torque_margin"]),
        solutions=tuple(tuple(q) for q in json.loads(d["solutions"])),
        seconds=float(d["seconds"]),
        **{k: None if d[k] is None else float(d[k]) for k in _ADDED})


def remove_store(path: str | os.PathLike[str]) -> None:
    """Delete a results file and its write-ahead log files, if there are any."""
    for suffix in ("", "-wal", "-shm"):
        with contextlib.suppress(FileNotFoundError):
            os.remove(os.fspath(path) + suffix)


class Store:
    """A results file (see the module docstring). Use as a context manager.

    Args:
        path: The SQLite file (created if missing).
        readonly: Open an existing file for reading only.
    """

    def __init__(self, path: str | os.PathLike[str], *, readonly: bool = False) -> None:
        self.path = os.fspath(path)
        self.readonly = readonly
        if readonly:
            self.conn = sqlite3.connect(f"file:{self.path}?mode=ro", uri=True)
        else:
            self.conn = sqlite3.connect(self.path)
            self.conn.execute("PRAGMA journal_mode=WAL")
            self.conn.execute("PRAGMA synchronous=NORMAL")
            with self.conn:
                self.conn.executescript(_SCHEMA)
                columns = {r[1] for r in self.conn.execute("PRAGMA table_info(results)")}
                for name in _ADDED:  # a file written before the column existed
                    if name not in columns:
                        self.conn.execute(f"ALTER TABLE results ADD COLUMN {name} REAL")

    def __enter__(self) -> Store:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        """Close the file. A writer checkpoints the write-ahead log into the file and
        leaves WAL mode, so that no ``-wal``/``-shm`` files stay beside it (a reader
        opening the closed file finds one file)."""
        if not self.readonly:
            with contextlib.suppress(sqlite3.Error):  # another connection holds it open
                self.conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
                self.conn.execute("PRAGMA journal_mode=DELETE")
        self.conn.close()

    # -- meta ---------------------------------------------------------------------------

    def meta(self, name: str) -> str | None:
        """A meta value, or ``None``."""
        row = self.conn.execute("SELECT value FROM meta WHERE name = ?", (name,)).fetchone()
        return None if row is None else str(row[0])

    def set_meta(self, **values: object) -> None:
        """Set meta values (stored as text)."""
        with self.conn:
            self.conn.executemany("INSERT OR REPLACE INTO meta (name, value) VALUES (?, ?)",
                                  [(k, str(v)) for k, v in values.items()])

    def is_empty(self) -> bool:
        """Whether nothing has been stored yet."""
        return self.meta("problem") is None and self.census_count() == 0

    # -- census -------------------------------------------------------------------------

    def add_census(self, rows: Iterable[tuple[int, str, str]]) -> None:
        """Store ``(index, key, signature)`` rows (one transaction)."""
        with self.conn:
            self.conn.executemany(
                "INSERT OR IGNORE INTO census (idx, key, signature) VALUES (?, ?, ?)", rows)

    def census_indices(self) -> Iterator[int]:
        """Indices already in the census, ascending (streamed in pages)."""
        last = -1
        while True:
            page = self.conn.execute("SELECT idx FROM census WHERE idx > ? ORDER BY idx "
                                     "LIMIT 10000", (last,)).fetchall()
            if not page:
                return
            for (idx,) in page:
                yield int(idx)
            last = int(page[-1][0])

    def census_rows(self) -> Iterator[tuple[int, str, str]]:
        """Every census row ``(index, key, signature)``, by index."""
        for idx, key, sig in self.conn.execute(
                "SELECT idx, key, signature FROM census ORDER BY idx"):
            yield int(idx), str(key), str(sig)

    def census_count(self) -> int:
        """Candidates in the census."""
        return int(self.conn.execute("SELECT COUNT(*) FROM census").fetchone()[0])

    def distinct_count(self) -> int:
        """Distinct mechanisms (signatures) in the census."""
        return int(self.conn.execute("SELECT COUNT(DISTINCT signature) FROM census")
                   .fetchone()[0])

    def representatives(self, after: int = -1, limit: int = 10000, *,
                        pending: bool = True) -> list[tuple[int, str]]:
        """``(index, key)`` of mechanisms' representatives with index > ``after``, not
        yet evaluated (``pending``), ascending, at most ``limit``."""
        sql = ("SELECT c.idx, c.key FROM census c WHERE c.idx > ? AND c.idx = "
               "(SELECT MIN(idx) FROM census d WHERE d.signature = c.signature)")
        if pending:
            sql += " AND NOT EXISTS (SELECT 1 FROM results r WHERE r.key = c.key)"
        rows = self.conn.execute(sql + " ORDER BY c.idx LIMIT ?", (after, limit)).fetchall()
        return [(int(i), str(k)) for i, k in rows]

    def duplicates(self, key: str) -> list[str]:
        """Keys of the other candidates with the same signature as ``key``."""
        rows = self.conn.execute(
            "SELECT c.key FROM census c JOIN census d ON c.signature = d.signature "
            "WHERE d.key = ? AND c.key != ? ORDER BY c.idx", (key, key)).fetchall()
        return [str(r[0]) for r in rows]

    # -- results ------------------------------------------------------------------------

    def add_results(self, evaluations: Iterable[Evaluation]) -> None:
        """Store evaluations (one transaction; a key already stored is kept)."""
        with self.conn:
            self.conn.executemany(
                f"INSERT OR IGNORE INTO results ({', '.join(_COLUMNS)}) VALUES "
                f"({', '.join('?' * len(_COLUMNS))})", [_row(e) for e in evaluations])

    def result_count(self, *, feasible: bool | None = None) -> int:
        """Stored evaluations (all, or only the feasible or infeasible ones)."""
        if feasible is None:
            return int(self.conn.execute("SELECT COUNT(*) FROM results").fetchone()[0])
        return int(self.conn.execute("SELECT COUNT(*) FROM results WHERE feasible = ?",
                                     (int(feasible),)).fetchone()[0])

    def results(self, *, feasible: bool | None = None) -> list[Evaluation]:
        """Stored evaluations, by enumeration index."""
        where = "" if feasible is None else f" WHERE feasible = {int(feasible)}"
        have = {r[1] for r in self.conn.execute("PRAGMA table_info(results)")}
        select = ", ".join(c if c in have else f"NULL AS {c}" for c in _COLUMNS)
        rows = self.conn.execute(f"SELECT {select} FROM results{where} "
                                 "ORDER BY idx").fetchall()
        return [_evaluation(r) for r in rows]

    def stage_counts(self) -> dict[str, int]:
        """How many evaluations ended at each stage."""
        rows = self.conn.execute("SELECT stage, COUNT(*) FROM results GROUP BY stage "
                                 "ORDER BY COUNT(*) DESC").fetchall()
        return {str(s): int(n) for s, n in rows}
