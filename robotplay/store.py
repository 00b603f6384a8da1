"""The experiment store: one embedded SQLite database per play session (``DIR/experiment.sqlite``).

Tables (every write is its own transaction, committed as soon as the thing exists; WAL
journal with ``synchronous=FULL``, so a kill -9 loses at most the item in progress):

- ``meta``: key -> JSON (format, version, the play config, the task, phase timings,
  learned_at, ...).
- ``books``: one row per finished database book (its samples and rotations are committed
  in the same transaction, so a book is there completely or not at all).
- ``samples``: every haptic sample: book, step, action, label, how the state was prepared,
  health, the experimenter's yaws, and the object-frame log as a compressed ``.npz`` blob.
- ``preps``: every rotation the robot made while building the database.
- ``classifiers``: one trained classifier per sensing action: JSON (parameters, CV accuracy,
  confusion, discrimination score) and an ``.npz`` blob (training matrix, labels,
  ``alpha_``). No pickle anywhere.
- ``rollouts``: every roll-out (ECM path, predicted and true state, reward, failure reason,
  steps) with its sensing and complex-skill logs as blobs.
- ``ecm``: ECM snapshots (JSON incl. the generator state): index 0 is the initial ECM,
  index r + 1 the ECM after roll-out r, written in the roll-out's transaction.

Unique keys make a duplicate impossible: a resumed session redoes only what is missing.
"""

from __future__ import annotations

import io
import json
import sqlite3
from pathlib import Path
from typing import Any

import numpy as np

from estimation.records import PrepRecord, SensingSample
from learning.classifiers import TrainedSensing, from_arrays, to_arrays
from learning.database import BookResult
from learning.ecm import ECM
from learning.rollout import RolloutRecord

FILENAME = "experiment.sqlite"
# What decides the haptic database (--database-from checks them): PlayConfig fields and the
# task's sections
DATABASE_FIELDS = ("samples_per_state", "db_mode")
DATABASE_TASK_FIELDS = ("world", "states", "robot_preparation", "sensing")
FORMAT = "robotplay-experiment"
VERSION = 2

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS books (book INTEGER PRIMARY KEY, wall_seconds REAL NOT NULL);
CREATE TABLE IF NOT EXISTS samples (
    book INTEGER NOT NULL, step INTEGER NOT NULL, action TEXT NOT NULL, label TEXT NOT NULL,
    prepared_by TEXT NOT NULL, healthy INTEGER NOT NULL, reason TEXT NOT NULL,
    true_yaw_before REAL, true_yaw_after REAL, sim_seconds REAL, wall_seconds REAL,
    log BLOB NOT NULL, PRIMARY KEY (book, step, action));
CREATE TABLE IF NOT EXISTS preps (
    book INTEGER NOT NULL, step INTEGER NOT NULL, skill TEXT NOT NULL, from_label TEXT NOT NULL,
    true_yaw_before REAL, true_yaw_after REAL, healthy INTEGER NOT NULL, reason TEXT NOT NULL,
    PRIMARY KEY (book, step));
CREATE TABLE IF NOT EXISTS classifiers (
    action TEXT PRIMARY KEY, doc TEXT NOT NULL, arrays BLOB NOT NULL);
CREATE TABLE IF NOT EXISTS rollouts (
    idx INTEGER PRIMARY KEY, prepared_state TEXT NOT NULL, measured_state TEXT NOT NULL,
    sensing TEXT, predicted_state TEXT, preparatory TEXT, success INTEGER NOT NULL,
    healthy INTEGER NOT NULL, updated INTEGER NOT NULL, reward_reason TEXT NOT NULL,
    failure_reason TEXT NOT NULL, state_after_prep TEXT, doc TEXT NOT NULL, logs BLOB);
CREATE TABLE IF NOT EXISTS ecm (idx INTEGER PRIMARY KEY, doc TEXT NOT NULL);
"""


class StoreError(Exception):
    """The store is missing, corrupt or not what the caller expects."""


# ---- blobs ------------------------------------------------------------------------------
def arrays_to_blob(arrays: dict[str, np.ndarray]) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def blob_to_arrays(blob: bytes) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(blob), allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def logs_to_blob(logs: dict[str, dict]) -> bytes:
    """``{name: haptic log}`` -> npz with keys ``name/arm/signal``."""
    arrays = {f"{name}/{arm}/{key}": np.asarray(v, np.float64)
              for name, log in logs.items() for arm, d in log.items() for key, v in d.items()}
    return arrays_to_blob(arrays)


def blob_to_logs(blob: bytes | None) -> dict[str, dict]:
    out: dict[str, dict] = {}
    if not blob:
        return out
    for k, v in blob_to_arrays(blob).items():
        name, arm, key = k.split("/")
        out.setdefault(name, {}).setdefault(arm, {})[key] = v
    return out


def _dumps(value: Any) -> str:
    return json.dumps(value, allow_nan=True)


# ---- the store --------------------------------------------------------------------------
class ExperimentStore:
    """SQLite store of one play session. ``ExperimentStore.create(dir, config)`` makes a
    new one; ``ExperimentStore.open(dir)`` opens an existing one (errors name the problem)."""

    def __init__(self, path: Path, conn: sqlite3.Connection):
        self.path = path
        self.conn = conn

    # -- opening -------------------------------------------------------------------------
    @staticmethod
    def _connect(path: Path) -> sqlite3.Connection:
        conn = sqlite3.connect(str(path), timeout=30.0)
        try:
            conn.execute("PRAGMA journal_mode=WAL")
            conn.execute("PRAGMA synchronous=FULL")
            conn.execute("PRAGMA foreign_keys=ON")
        except sqlite3.DatabaseError as e:
            conn.close()
            raise StoreError(f"{path}: not a robotplay experiment store (corrupt or another "
                             f"kind of file: {e})") from None
        return conn

    @classmethod
    def create(cls, directory: str | Path, config: dict, task: dict) -> ExperimentStore:
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        path = d / FILENAME
        if path.exists():
            raise StoreError(f"{path} already exists (continue it with --resume, or choose "
                             f"another output folder)")
        conn = cls._connect(path)
        with conn:
            conn.executescript(_SCHEMA)
            conn.executemany("INSERT INTO meta VALUES (?, ?)",
                             [("format", _dumps(FORMAT)), ("version", _dumps(VERSION)),
                              ("config", _dumps(config)), ("task", _dumps(task))])
        return cls(path, conn)

    @classmethod
    def open(cls, directory: str | Path) -> ExperimentStore:
        d = Path(directory)
        if not d.is_dir():
            raise StoreError(f"model folder {d} does not exist")
        path = d / FILENAME
        if not path.is_file():
            raise StoreError(f"{d} holds no experiment store ({FILENAME} missing): is it the "
                             f"--out folder of a 'robotplay play' run?")
        conn = cls._connect(path)
        try:
            check = conn.execute("PRAGMA quick_check").fetchone()[0]
            if check != "ok":
                raise sqlite3.DatabaseError(check)
            rows = dict(conn.execute("SELECT key, value FROM meta").fetchall())
            for table in ("books", "samples", "preps", "classifiers", "rollouts", "ecm"):
                conn.execute(f"SELECT count(*) FROM {table}").fetchone()
        except sqlite3.DatabaseError as e:
            conn.close()
            raise StoreError(f"{path}: damaged or not a robotplay experiment store "
                             f"({str(e)[:120]}); restore it from a copy, or start afresh in "
                             f"another --out") from None
        if json.loads(rows.get("format", "null")) != FORMAT or \
                json.loads(rows.get("version", "null")) != VERSION:
            conn.close()
            raise StoreError(f"{path}: not a {FORMAT} v{VERSION} store")
        return cls(path, conn)

    def close(self) -> None:
        self.conn.close()

    def __enter__(self) -> ExperimentStore:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # -- meta ----------------------------------------------------------------------------
    def get_meta(self, key: str, default: Any = None) -> Any:
        row = self.conn.execute("SELECT value FROM meta WHERE key = ?", (key,)).fetchone()
        return default if row is None else json.loads(row[0])

    def set_meta(self, key: str, value: Any) -> None:
        with self.conn:
            self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (key, _dumps(value)))

    def config(self) -> dict:
        return self.get_meta("config")

    def task(self):
        """The task the session learns, as stored with it (:class:`tasks.Task`)."""
        from tasks import TaskError, task_from_dict

        doc = self.get_meta("task")
        if doc is None:
            raise StoreError(f"{self.path} holds no task")
        try:
            return task_from_dict(doc, f"{self.path} (stored task)")
        except TaskError as e:
            raise StoreError(str(e)) from None

    # -- database ------------------------------------------------------------------------
    def done_books(self) -> set[int]:
        return {r[0] for r in self.conn.execute("SELECT book FROM books")}

    def add_book(self, result: BookResult) -> None:
        with self.conn:
            self.conn.execute("INSERT INTO books VALUES (?, ?)",
                              (result.book, result.wall_seconds))
            self.conn.executemany(
                "INSERT INTO samples VALUES (?,?,?,?,?,?,?,?,?,?,?,?)",
                [(x.book, x.step, x.action, x.label, x.prepared_by, int(x.healthy), x.reason,
                  x.true_yaw_before, x.true_yaw_after, x.sim_seconds, x.wall_seconds,
                  logs_to_blob({"log": x.log})) for x in result.samples])
            self.conn.executemany(
                "INSERT INTO preps VALUES (?,?,?,?,?,?,?,?)",
                [(p.book, p.step, p.skill, p.from_label, p.true_yaw_before, p.true_yaw_after,
                  int(p.healthy), p.reason) for p in result.preps])

    def copy_database(self, source: str | Path) -> dict:
        """Copy the finished database books (samples, rotations) of the store in ``source``
        into this new store, in one transaction; the source must agree on what decides the
        database (:data:`DATABASE_FIELDS` of the config, :data:`DATABASE_TASK_FIELDS` of the
        task). Returns the provenance (also stored as meta ``database_from``)."""
        if self.done_books() or self.n_rollouts():
            raise StoreError("--database-from: this store already holds data")
        with ExperimentStore.open(source) as src:
            mine, theirs = self.config(), src.config()
            clash = {k: (mine.get(k), theirs.get(k)) for k in DATABASE_FIELDS
                     if mine.get(k) != theirs.get(k)}
            my_task = _with_defaults(self.get_meta("task") or {})
            their_task = _with_defaults(src.get_meta("task") or {})
            clash.update({f"task.{k}": ("this task's", "another")
                          for k in DATABASE_TASK_FIELDS
                          if my_task.get(k) != their_task.get(k)})
            if clash:
                raise StoreError(f"--database-from {source}: the database was made with other "
                                 "settings: " + ", ".join(f"{k}={v!r} (source {w!r})"
                                                          for k, (v, w) in clash.items()))
            books = sorted(src.done_books())
            if len(books) < mine["samples_per_state"]:
                raise StoreError(f"--database-from {source}: it holds {len(books)} finished "
                                 f"books, this session needs {mine['samples_per_state']}")
            src_path = str(src.path)
            src_wall = (src.get_meta("wall_seconds", {}) or {}).get("database")
        prov = {"path": Path(source).name, "books": len(books),
                "source_seed": theirs.get("seed"), "database_wall_seconds": src_wall}
        self.conn.execute("ATTACH DATABASE ? AS src", (src_path,))
        try:
            with self.conn:
                for table in ("books", "samples", "preps"):
                    self.conn.execute(f"INSERT INTO {table} SELECT * FROM src.{table}")
                self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)",
                                  ("database_from", _dumps(prov)))
        finally:
            self.conn.execute("DETACH DATABASE src")
        return prov

    def samples(self, action: str | None = None) -> list[SensingSample]:
        q = "SELECT * FROM samples" + (" WHERE action = ?" if action else "") + \
            " ORDER BY book, step, action"
        out = []
        for r in self.conn.execute(q, (action,) if action else ()):
            log = blob_to_logs(r[11]).get("log", {})
            out.append(SensingSample(
                book=r[0], step=r[1], action=r[2], label=r[3], prepared_by=r[4], log=log,
                healthy=bool(r[5]), reason=r[6], true_yaw_before=r[7], true_yaw_after=r[8],
                sim_seconds=r[9], wall_seconds=r[10]))
        return out

    def preps(self) -> list[PrepRecord]:
        return [PrepRecord(r[0], r[1], r[2], r[3], r[4], r[5], bool(r[6]), r[7])
                for r in self.conn.execute("SELECT * FROM preps ORDER BY book, step")]

    def sample_keys(self) -> list[tuple[int, int, str]]:
        return list(self.conn.execute(
            "SELECT book, step, action FROM samples ORDER BY book, step, action"))

    # -- training ------------------------------------------------------------------------
    def has_training(self) -> bool:
        return self.conn.execute("SELECT count(*) FROM ecm WHERE idx = 0").fetchone()[0] > 0

    def save_training(self, trained: dict[str, TrainedSensing], ecm: ECM) -> None:
        """Classifiers, scores and the initial ECM, in one transaction."""
        with self.conn:
            for action, t in trained.items():
                doc, arrays = to_arrays(t)
                self.conn.execute("INSERT INTO classifiers VALUES (?, ?, ?)",
                                  (action, _dumps(doc), arrays_to_blob(arrays)))
            self.conn.execute("INSERT INTO ecm VALUES (0, ?)", (ecm.to_json(),))
            self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)",
                              ("scores", _dumps({a: {"cv_accuracy": t.cv_accuracy,
                                                     "score": t.score, "alpha": t.alpha,
                                                     "n_samples": t.n_samples}
                                                 for a, t in trained.items()})))

    def load_classifiers(self) -> dict[str, TrainedSensing]:
        out = {}
        for action, doc, blob in self.conn.execute(
                "SELECT action, doc, arrays FROM classifiers ORDER BY rowid"):
            try:
                out[action] = from_arrays(json.loads(doc), blob_to_arrays(blob))
            except (ValueError, KeyError, OSError) as e:
                raise StoreError(f"{self.path}: classifier {action!r} is corrupt ({e})") \
                    from None
        return out

    # -- roll-outs -----------------------------------------------------------------------
    def n_rollouts(self) -> int:
        return self.conn.execute("SELECT count(*) FROM rollouts").fetchone()[0]

    def add_rollout(self, rec: RolloutRecord, ecm: ECM, meta: dict | None = None) -> None:
        """The roll-out, the ECM after it and ``meta`` entries, in one transaction (in
        order)."""
        n = self.n_rollouts()
        if rec.index != n:
            raise StoreError(f"roll-out {rec.index} out of order (store has {n})")
        with self.conn:
            self.conn.execute(
                "INSERT INTO rollouts VALUES (?,?,?,?,?,?,?,?,?,?,?,?,?,?)",
                (rec.index, rec.prepared_state, rec.measured_state, rec.sensing,
                 rec.predicted_state, rec.preparatory, int(rec.success), int(rec.healthy),
                 int(rec.updated), rec.reward_reason, rec.failure_reason, rec.state_after_prep,
                 _dumps(rec.meta()), logs_to_blob(rec.logs) if rec.logs else None))
            self.conn.execute("INSERT INTO ecm VALUES (?, ?)", (rec.index + 1, ecm.to_json()))
            for k, v in (meta or {}).items():
                self.conn.execute("INSERT OR REPLACE INTO meta VALUES (?, ?)", (k, _dumps(v)))

    def rollouts(self, with_logs: bool = False) -> list[RolloutRecord]:
        out = []
        for doc, blob in self.conn.execute("SELECT doc, logs FROM rollouts ORDER BY idx"):
            rec = RolloutRecord(**json.loads(doc))
            if with_logs:
                rec.logs = blob_to_logs(blob)
            out.append(rec)
        return out

    def rollout(self, index: int, with_logs: bool = True) -> RolloutRecord:
        row = self.conn.execute("SELECT doc, logs FROM rollouts WHERE idx = ?",
                                (index,)).fetchone()
        if row is None:
            raise StoreError(f"no roll-out {index} in {self.path}")
        rec = RolloutRecord(**json.loads(row[0]))
        if with_logs:
            rec.logs = blob_to_logs(row[1])
        return rec

    def latest_ecm(self) -> ECM:
        row = self.conn.execute("SELECT doc FROM ecm ORDER BY idx DESC LIMIT 1").fetchone()
        if row is None:
            raise StoreError(f"{self.path} holds no trained model yet (the play session "
                             f"did not reach the roll-outs)")
        try:
            return ECM.from_json(row[0])
        except (ValueError, KeyError) as e:
            raise StoreError(f"{self.path}: ECM snapshot is corrupt ({e})") from None

    def ecm_snapshot(self, index: int) -> ECM:
        row = self.conn.execute("SELECT doc FROM ecm WHERE idx = ?", (index,)).fetchone()
        if row is None:
            raise StoreError(f"no ECM snapshot {index} in {self.path}")
        return ECM.from_json(row[0])

    def ecm_json(self) -> str:
        """The latest ECM's JSON (exact, as stored)."""
        row = self.conn.execute("SELECT doc FROM ecm ORDER BY idx DESC LIMIT 1").fetchone()
        if row is None:
            raise StoreError(f"{self.path} holds no ECM")
        return row[0]

    def counts(self) -> dict[str, int]:
        return {t: self.conn.execute(f"SELECT count(*) FROM {t}").fetchone()[0]
                for t in ("books", "samples", "preps", "classifiers", "rollouts", "ecm")}


def _with_defaults(task: dict) -> dict:
    """A stored task as today's loader reads it (fields added since then take their
    defaults), so a database from an older session stays reusable; as stored if it no
    longer loads."""
    from tasks.task import TaskError, task_from_dict
    try:
        return task_from_dict(task).to_dict() if task else task
    except TaskError:
        return task

