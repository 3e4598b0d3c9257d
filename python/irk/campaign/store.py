"""The campaign database (SQLite): one row per episode and method, written by the one client that
holds its lock, each batch in one transaction; an episode's rows go in together or not at all, and
a row already there is kept (the key is the episode and the method), so a resumed campaign neither
loses nor repeats an episode. A file that is not an irk campaign database is never opened for
writing: its header's application_id says whose it is."""

from __future__ import annotations

import fcntl
import json
import math
import os
import sqlite3
from typing import Any, Dict, Iterable, List, Optional, Set

from .. import InputError

APPLICATION_ID = 0x69726B43  # "irkC"
SCHEMA_VERSION = 1
HEADER = b"SQLite format 3\x00"

# The metrics of summary.json that get a column of their own (all of them are in `metrics`, as JSON).
COLUMNS = ("min_clearance", "max_penetration_of_safety_distance", "max_position_violation", "max_velocity_ratio",
           "max_acceleration_ratio", "max_jerk_ratio", "position_error_rms", "position_error_max",
           "position_error_rms_after_settle", "position_error_max_after_settle", "orientation_error_rms",
           "orientation_error_max", "orientation_error_max_after_settle", "jerk_rms", "acceleration_reversals",
           "acceleration_reversals_unforced", "sigma_min", "steps")

SCHEMA = f"""
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE results(
  episode INTEGER NOT NULL, method TEXT NOT NULL, seed INTEGER NOT NULL, robot TEXT NOT NULL,
  family TEXT NOT NULL, cell INTEGER NOT NULL, parameters TEXT NOT NULL, safety_distance REAL,
  error TEXT NOT NULL, {", ".join(f"{c} REAL" for c in COLUMNS)}, metrics TEXT NOT NULL,
  PRIMARY KEY(episode, method));
PRAGMA application_id = {APPLICATION_ID};
PRAGMA user_version = {SCHEMA_VERSION};
"""


def _refuse(path: str, why: str) -> InputError:
    return InputError(f"{path}: {why}; it is left as it was (name a new file, or the database of this campaign)")


def _check_header(path: str) -> None:
    """Refuses, from its first 100 bytes only, a file that is not an irk campaign database."""
    try:
        with open(path, "rb") as f:
            head = f.read(100)
    except OSError as e:
        raise InputError(f"{path}: cannot read the database ({e.strerror})") from None
    if len(head) < 100 or not head.startswith(HEADER):
        raise _refuse(path, "not an irk campaign database (not an SQLite file)")
    if int.from_bytes(head[68:72], "big") != APPLICATION_ID:
        raise _refuse(path, "an SQLite database that irk campaign did not write (its application_id is not irk's)")


def _finite(value: Any) -> Any:
    return value if not isinstance(value, float) or math.isfinite(value) else None


class Store:
    """An open campaign database; writer() also holds its lock until close()."""

    def __init__(self, path: str, connection: sqlite3.Connection, lock_fd: Optional[int]):
        self.path, self.db, self._lock = path, connection, lock_fd

    # --- opening ---------------------------------------------------------------------------------
    @classmethod
    def reader(cls, path: str) -> "Store":
        """A database to read (show, report): refused unless irk wrote it."""
        if not os.path.exists(path):
            raise InputError(f"{path}: no such database")
        _check_header(path)
        db = sqlite3.connect(f"file:{os.path.abspath(path)}?mode=ro", uri=True)
        store = cls(path, db, None)
        store._check_schema()
        return store

    @classmethod
    def writer(cls, path: str, meta: Dict[str, str]) -> "Store":
        """The database of a campaign run: made new, or the one an earlier run of this same campaign
        made (its record of the campaign must match meta's digest). The one writer: a second client
        is refused while the first holds the lock."""
        path = os.path.abspath(path)
        if not os.path.exists(path):
            cls._create(path, meta)
        _check_header(path)
        fd = os.open(path, os.O_RDWR)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise InputError(f"{path}: another irk campaign client is writing this database; "
                             "wait for it or stop it (the same command resumes)") from None
        try:
            probe = cls.reader(path)
            recorded = probe.meta()
            probe.db.close()
            if recorded.get("digest") != meta["digest"]:
                raise _refuse(path, f"holds campaign {recorded.get('name')!r} of {recorded.get('file')}, "
                                    "not this campaign file's text (a campaign resumes only with the same file)")
            db = sqlite3.connect(path, isolation_level=None, timeout=30)
        except BaseException:
            os.close(fd)
            raise
        return cls(path, db, fd)

    @staticmethod
    def _create(path: str, meta: Dict[str, str]) -> None:
        """A new database, made beside and linked into place (never over a file that appeared meanwhile)."""
        folder = os.path.dirname(path)
        if not os.path.isdir(folder):
            raise InputError(f"{path}: no such folder {folder}")
        tmp = os.path.join(folder, f".{os.path.basename(path)}.irk-new-{os.getpid()}")
        try:
            db = sqlite3.connect(tmp)
            db.executescript(SCHEMA)
            db.executemany("INSERT INTO meta VALUES (?, ?)", sorted(meta.items()))
            db.commit()
            db.close()
            try:
                os.link(tmp, path)
            except FileExistsError:
                pass  # another client made it first: it is checked as any existing file
        except OSError as e:
            raise InputError(f"{path}: cannot write the database ({e.strerror})") from None
        finally:
            if os.path.exists(tmp):
                os.unlink(tmp)

    def _check_schema(self) -> None:
        try:
            (version,) = self.db.execute("PRAGMA user_version").fetchone()
            tables = {r[0] for r in self.db.execute("SELECT name FROM sqlite_master WHERE type='table'")}
            if version != SCHEMA_VERSION or not {"meta", "results"} <= tables:
                raise _refuse(self.path, f"an irk campaign database of another version ({version})")
            (ok,) = self.db.execute("PRAGMA quick_check").fetchone()
        except sqlite3.DatabaseError as e:
            raise _refuse(self.path, f"a corrupt database ({e})") from None
        if ok != "ok":
            raise _refuse(self.path, f"a corrupt database ({ok})")

    def close(self) -> None:
        if self.db is None:
            return
        self.db.close()
        self.db = None
        if self._lock is not None:
            os.close(self._lock)
            self._lock = None

    # --- reading and writing ---------------------------------------------------------------------
    def meta(self) -> Dict[str, str]:
        return dict(self.db.execute("SELECT key, value FROM meta"))

    def done(self) -> Set[int]:
        return {r[0] for r in self.db.execute("SELECT DISTINCT episode FROM results")}

    def insert(self, rows: Iterable[Dict[str, Any]], parameters: List[Dict[str, Any]]) -> int:
        """Writes rows in one transaction; a row already there is kept. Returns how many were new."""
        values = []
        for r in rows:
            m = r["metrics"]
            values.append((r["episode"], r["method"], r["seed"], r["robot"], r["family"], r["cell"],
                           json.dumps(parameters[r["cell"]], sort_keys=True), _finite(r["safety_distance"]), r["error"],
                           *(_finite(m.get(c)) for c in COLUMNS), json.dumps(m, sort_keys=True)))
        marks = ", ".join("?" * (9 + len(COLUMNS) + 1))
        before = self.db.total_changes
        self.db.execute("BEGIN IMMEDIATE")
        try:
            self.db.executemany(f"INSERT OR IGNORE INTO results VALUES ({marks})", values)
            self.db.execute("COMMIT")
        except BaseException:
            self.db.execute("ROLLBACK")
            raise
        return self.db.total_changes - before

    def rows(self, where: str = "", args: tuple = ()) -> List[sqlite3.Row]:
        self.db.row_factory = sqlite3.Row
        return list(self.db.execute(f"SELECT * FROM results {where} ORDER BY episode, method", args))
