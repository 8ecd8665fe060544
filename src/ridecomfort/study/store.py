"""Results store: every evaluation written to SQLite as it completes, keyed by the design.

Table ``evaluations``: ``key`` (the design's variable values, exact, as JSON: the primary
key), ``stage`` (which method asked), ``inputs`` and ``outputs`` (JSON), ``status``
(``ok`` / ``failed``), ``error`` (the reason), ``run`` (the id of the process run that
evaluated it) and ``evaluated_at``. A block is committed in one transaction, so a killed
study loses at most the block in flight; :meth:`ResultStore.lookup` lets a resumed study
take every stored design instead of evaluating it again.
"""

from __future__ import annotations

import json
import sqlite3
import time
import uuid
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

SCHEMA = """
CREATE TABLE IF NOT EXISTS evaluations (
    key TEXT PRIMARY KEY,
    stage TEXT NOT NULL,
    inputs TEXT NOT NULL,
    outputs TEXT,
    status TEXT NOT NULL,
    error TEXT,
    run TEXT NOT NULL,
    evaluated_at REAL NOT NULL
);
CREATE TABLE IF NOT EXISTS meta (name TEXT PRIMARY KEY, value TEXT NOT NULL);
"""


def design_key(row: Sequence[float]) -> str:
    """Exact key of a design: its values' shortest round-trip representations."""
    return json.dumps([float(value) for value in row])


class ResultStore:
    """An SQLite file of evaluations.

    Parameters
    ----------
    path
        Database file (created if missing).
    variables, columns
        Variable and response column names of the study (checked against a stored study on
        resume).
    fresh
        Start empty (delete stored rows) instead of resuming.
    """

    def __init__(
        self,
        path: str | Path,
        variables: Sequence[str],
        columns: Sequence[str],
        fresh: bool = False,
    ) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.variables = list(variables)
        self.columns = list(columns)
        self.run = uuid.uuid4().hex[:12]
        self._db = sqlite3.connect(self.path)
        self._db.executescript(SCHEMA)
        if fresh:
            self._db.execute("DELETE FROM evaluations")
            self._db.execute("DELETE FROM meta")
        signature = json.dumps({"variables": self.variables, "columns": self.columns})
        stored = self._db.execute("SELECT value FROM meta WHERE name='signature'").fetchone()
        if stored is None:
            self._db.execute("INSERT INTO meta VALUES ('signature', ?)", (signature,))
        elif stored[0] != signature:
            from ridecomfort.errors import ModelError

            raise ModelError(
                "the results store holds another study (other variables or responses); "
                "run without --resume to start again, or use another --out folder",
                source=str(self.path),
            )
        self._db.commit()

    def close(self) -> None:
        self._db.close()

    def lookup(self, X: NDArray[np.float64]) -> tuple[NDArray[np.bool_], NDArray, list]:
        """Stored results of designs X: found flags, values (NaN where missing or failed),
        status per row (None where missing)."""
        keys = [design_key(row) for row in X]
        found = np.zeros(len(keys), dtype=bool)
        values = np.full((len(keys), len(self.columns)), np.nan)
        status: list = [None] * len(keys)
        index = {key: i for i, key in enumerate(keys)}
        for start in range(0, len(keys), 500):
            chunk = keys[start : start + 500]
            marks = ",".join("?" * len(chunk))
            query = f"SELECT key, outputs, status FROM evaluations WHERE key IN ({marks})"
            for key, outputs, state in self._db.execute(query, chunk):
                i = index[key]
                found[i] = True
                status[i] = state
                if outputs:
                    values[i] = [np.nan if v is None else v for v in json.loads(outputs)]
        return found, values, status

    def write(
        self, stage: str, X: NDArray, values: NDArray, ok: NDArray, reasons: list[str]
    ) -> None:
        """Store a block of evaluations in one transaction (a design already stored is kept)."""
        now = time.time()
        rows = []
        for x, y, good, reason in zip(X, values, ok, reasons, strict=True):
            outputs = json.dumps([None if not np.isfinite(v) else float(v) for v in y])
            rows.append(
                (
                    design_key(x),
                    stage,
                    json.dumps(dict(zip(self.variables, map(float, x), strict=True))),
                    outputs,
                    "ok" if good else "failed",
                    None if good else reason,
                    self.run,
                    now,
                )
            )
        with self._db:
            self._db.executemany(
                "INSERT OR IGNORE INTO evaluations VALUES (?, ?, ?, ?, ?, ?, ?, ?)", rows
            )

    def count(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM evaluations").fetchone()[0])

    def dataframe(self):
        """All evaluations as a pandas DataFrame: variables, response columns, stage,
        status, error, run."""
        import pandas as pd

        records = []
        for stage, inputs, outputs, state, error, run in self._db.execute(
            "SELECT stage, inputs, outputs, status, error, run FROM evaluations ORDER BY rowid"
        ):
            record = json.loads(inputs)
            values = json.loads(outputs) if outputs else [None] * len(self.columns)
            record.update(
                {c: (np.nan if v is None else v) for c, v in zip(self.columns, values, strict=True)}
            )
            record.update({"stage": stage, "status": state, "error": error, "run": run})
            records.append(record)
        return pd.DataFrame.from_records(
            records, columns=[*self.variables, *self.columns, "stage", "status", "error", "run"]
        )

    def export(self, path: str | Path) -> Path:
        """Write every evaluation to CSV or Parquet (by the file's suffix)."""
        path = Path(path)
        frame = self.dataframe()
        if path.suffix == ".parquet":
            frame.to_parquet(path, index=False)
        else:
            frame.to_csv(path, index=False)
        return path
