"""The results table: appended row by row, read back whole, resumable after a crash."""

from __future__ import annotations

from rehab_sweep import table

COLS = ["key", "x", "status", "error"]


def test_rows_are_appended_and_read_back_with_every_digit(tmp_path):
    p = tmp_path / "runs.csv"
    with table.Table(p, COLS) as t:
        t.append({"key": "a", "x": 0.1 + 0.2, "status": "ok", "error": ""})
        t.append({"key": "b", "x": None, "status": "error", "error": 'exit 2: "bad", really'})
        # Flushed as it goes: a reader sees both rows before the table is closed.
        assert [r["key"] for r in table.read(p)[1]] == ["a", "b"]
        assert t.done() == {"a"}
    header, rows = table.read(p)
    assert header == COLS
    assert float(rows[0]["x"]) == 0.1 + 0.2
    assert rows[1]["x"] == "" and rows[1]["error"] == 'exit 2: "bad", really'


def test_a_half_written_last_line_is_dropped_and_repaired(tmp_path):
    p = tmp_path / "runs.csv"
    with table.Table(p, COLS) as t:
        t.append({"key": "a", "x": 1.0, "status": "ok", "error": ""})
    with open(p, "a") as f:
        f.write("b,2.0,o")  # a process killed mid-write
    assert [r["key"] for r in table.read(p)[1]] == ["a"]
    t = table.Table(p, COLS)
    assert t.done() == {"a"}
    t.append({"key": "c", "x": 3.0, "status": "ok", "error": ""})
    t.close()
    text = p.read_text()
    assert "b,2.0" not in text
    assert [r["key"] for r in table.read(p)[1]] == ["a", "c"]


def test_close_keeps_one_row_per_key_in_the_sweeps_order(tmp_path):
    p = tmp_path / "runs.csv"
    t = table.Table(p, COLS)
    t.append({"key": "b", "x": 1.0, "status": "error", "error": "timed out"})
    t.append({"key": "a", "x": 2.0, "status": "ok", "error": ""})
    t.append({"key": "b", "x": 3.0, "status": "ok", "error": ""})  # the retry
    t.append({"key": "z", "x": 4.0, "status": "ok", "error": ""})  # not in this sweep
    t.close(order=["a", "b"])
    rows = table.read(p)[1]
    assert [(r["key"], r["x"]) for r in rows] == [("a", "2.0"), ("b", "3.0"), ("z", "4.0")]


def test_a_new_column_keeps_the_old_rows(tmp_path):
    p = tmp_path / "runs.csv"
    with table.Table(p, COLS) as t:
        t.append({"key": "a", "x": 1.0, "status": "ok", "error": ""})
    t = table.Table(p, ["key", "x", "y", "status", "error"])
    t.append({"key": "b", "x": 2.0, "y": "new", "status": "ok", "error": ""})
    t.close()
    header, rows = table.read(p)
    assert header == ["key", "x", "y", "status", "error"]
    assert rows[0] == {"key": "a", "x": "1.0", "y": "", "status": "ok", "error": ""}
    assert rows[1]["y"] == "new"


def test_a_missing_or_empty_table_has_nothing_done(tmp_path):
    assert table.read(tmp_path / "none.csv") == ([], [])
    (tmp_path / "empty.csv").write_text("")
    t = table.Table(tmp_path / "empty.csv", COLS)
    assert t.done() == set()
    t.close()
