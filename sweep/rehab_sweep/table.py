"""The results table: one CSV row per run, appended (and flushed) as each run finishes, so an
interrupted sweep keeps every run it finished and a re-run only does what is missing.

A process killed in the middle of a write can leave a last line without its newline: such a
line is dropped when the table is opened again (that run simply runs again).
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any


def _complete_text(path: Path) -> str:
    """The file's text up to its last complete line."""
    data = path.read_bytes()
    cut = data.rfind(b"\n")
    return data[: cut + 1].decode() if cut >= 0 else ""


def read(path: str | Path) -> tuple[list[str], list[dict[str, str]]]:
    """(header, rows) of a table; a missing file is an empty table."""
    path = Path(path)
    if not path.exists():
        return [], []
    text = _complete_text(path)
    if not text:
        return [], []
    reader = csv.reader(io.StringIO(text, newline=""))
    header = next(reader)
    rows = []
    for fields in reader:
        if len(fields) != len(header):
            continue  # a damaged line: its run is not done
        rows.append(dict(zip(header, fields, strict=True)))
    return header, rows


def _write_all(path: Path, header: list[str], rows: Iterable[dict[str, Any]]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: _cell(r.get(k)) for k in header})
    os.replace(tmp, path)


def _cell(v: Any) -> Any:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)  # every digit: the table's figures equal the run's
    return v


class Table:
    """A results table open for appending."""

    def __init__(self, path: str | Path, columns: list[str]):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        old_header, old_rows = read(self.path)
        # Columns of an earlier version of the sweep (say, a parameter since dropped) stay.
        self.columns = list(columns) + [c for c in old_header if c not in columns]
        self.rows: dict[str, dict[str, Any]] = {}
        for r in old_rows:
            self.rows[r["key"]] = r  # a key written twice: the later row wins
        needs_rewrite = (
            old_header != self.columns
            or len(old_rows) != len(self.rows)
            or (
                self.path.exists()
                and self.path.stat().st_size != len(_complete_text(self.path).encode())
            )
        )
        if needs_rewrite or not self.path.exists():
            _write_all(self.path, self.columns, self.rows.values())
        self._file = open(self.path, "a", newline="")
        self._writer = csv.DictWriter(self._file, fieldnames=self.columns, extrasaction="ignore")

    def done(self) -> set[str]:
        """Keys of the runs that finished without an error."""
        return {k for k, r in self.rows.items() if r.get("status") == "ok"}

    def append(self, row: dict[str, Any]) -> None:
        self._writer.writerow({k: _cell(row.get(k)) for k in self.columns})
        self._file.flush()
        self.rows[row["key"]] = row

    def close(self, order: list[str] | None = None) -> None:
        """Close, rewriting the table with one row per key: the sweep's runs in `order`
        first, then any others an earlier version of the sweep left."""
        self._file.close()
        rank = {k: i for i, k in enumerate(order or [])}
        rows = sorted(self.rows.values(), key=lambda r: (rank.get(r["key"], len(rank)), r["key"]))
        _write_all(self.path, self.columns, rows)

    def __enter__(self) -> Table:
        return self

    def __exit__(self, *exc: Any) -> None:
        if not self._file.closed:
            self._file.close()
