"""Sweeps on a real LocalCluster with two workers: every run present, each row equal to the same
run done one by one, a killed worker loses no run, an interrupted sweep resumes with only what is
missing, a failed run is a row with its error."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from conftest import assert_row_is, one_by_one

from rehab_sweep import report, runner, spec, table

# 10 patients x 3 thresholds a x 2 levels c = 60 runs of 20 s; a push at 12 s makes some of
# them stop, depending on the patient, a and c.
SWEEP = """
name = "test60"
seed = 11
stop = {stop}

[scenario]
period = 10.0
duration = {stop}

[[scenario.pushes]]
start = 12.0
duration = 5.0
ramp = 0.3
f_par = 15.0
f_ort = 15.0

[population]
size = 10
k_h = 20.0
d_h = {{ dist = "uniform", low = 2.0, high = 8.0 }}
f_par = {{ dist = "uniform", low = -3.0, high = 1.5 }}
f_ort = {{ dist = "normal", mean = 0.5, sd = 0.3, min = 0.0 }}

[controller]
a = [0.2, 0.2618, 0.35]
c = [-0.5, -0.1]
d = -0.8
"""
HEAD = "period = 10.0\nduration = {stop}"
TAIL = "[[pushes]]\nstart = 12.0\nduration = 5.0\nramp = 0.3\nf_par = 15.0\nf_ort = 15.0\n"


def sweep_of(stop: float) -> spec.Sweep:
    return spec.parse(SWEEP.format(stop=stop), "test60.toml")


def reference(tools, rows, stop, tmp: Path) -> dict[str, dict]:
    """The one-by-one summaries of `rows`, by key."""
    tmp.mkdir(parents=True, exist_ok=True)
    head = HEAD.format(stop=stop)
    return {r["key"]: one_by_one(tools, r, head, TAIL, tmp) for r in rows}


def test_a_60_run_sweep_has_every_row_and_equals_the_runs_one_by_one(tools, client, tmp_path):
    sweep = sweep_of(20.0)
    assert len(sweep.runs) == 60
    out = runner.run_sweep(
        sweep,
        tmp_path / "runs.csv",
        client=client,
        progress=False,
        **{k: tools[k] for k in ("cosim", "controller", "leg")},
    )
    # how fast it is goes in the benchmark (rehab_sweep.bench), not in a test
    assert out.complete and out.ran == 60 and out.failed == 0

    header, rows = table.read(tmp_path / "runs.csv")
    assert [r["key"] for r in rows] == [r.key for r in sweep.runs], "one row per run, in order"
    ref = reference(tools, rows, 20.0, tmp_path / "ref")
    for r in rows:
        assert_row_is(r, ref[r["key"]])
    # The population really varies what the sweep measures.
    assert 0 < sum(int(r["stopped"]) for r in rows) < 60
    assert len({r["rms_e"] for r in rows}) > 30

    # The report's stop rates are those of the one-by-one runs.
    pngs = report.write(tmp_path / "runs.csv")
    assert sorted(p.name for p in pngs) == [
        "mode_shares.png",
        "peak_torque.png",
        "rms_error.png",
        "stop_rate.png",
    ]
    for p in pngs:
        data = p.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000, p
    rates = report.stop_rates(rows, "controller.c", "controller.a")
    for a in ("0.2", "0.2618", "0.35"):
        for c in ("-0.5", "-0.1"):
            mine = [r for r in rows if r["controller.a"] == a and r["controller.c"] == c]
            stopped = sum(ref[r["key"]]["safety_stop_count"] > 0 for r in mine)
            assert rates[a][c] == (stopped, 10)


def test_a_failed_run_is_a_row_with_its_error(tools, client, tmp_path):
    # c = -0.5 is below d = -0.45: the controller refuses it at initialization.
    text = SWEEP.format(stop=5.0).replace("size = 10", "size = 2").replace("d = -0.8", "d = -0.45")
    sweep = spec.parse(text, "bad.toml")
    out = runner.run_sweep(
        sweep,
        tmp_path / "runs.csv",
        client=client,
        progress=False,
        **{k: tools[k] for k in ("cosim", "controller", "leg")},
    )
    assert out.complete and out.total == 12 and out.failed == 6
    _, rows = table.read(tmp_path / "runs.csv")
    assert len(rows) == 12
    for r in rows:
        if r["controller.c"] == "-0.5":
            assert r["status"] == "error"
            assert "exit 2" in r["error"] and "parameter d: must be < c" in r["error"], r["error"]
            assert r["rms_e"] == ""
        else:
            assert r["status"] == "ok" and r["error"] == "" and float(r["rms_e"]) > 0


def test_shipped_tools_give_the_same_rows(tools, client, tmp_path):
    # Without a shared file system the binary and FMUs travel to the workers as bytes.
    sweep = spec.parse(SWEEP.format(stop=5.0).replace("size = 10", "size = 2"), "ship.toml")
    kw = {k: tools[k] for k in ("cosim", "controller", "leg")}
    by_path = runner.run_sweep(
        sweep, tmp_path / "a" / "runs.csv", client=client, progress=False, ship=False, **kw
    )
    shipped = runner.run_sweep(
        sweep, tmp_path / "b" / "runs.csv", client=client, progress=False, ship=True, **kw
    )
    assert shipped.complete and shipped.failed == 0
    for key, row in by_path.rows.items():
        other = shipped.rows[key]
        for col in row:
            if col not in ("wall_s", "worker"):
                assert str(other[col]) == str(row[col]), col


def test_killing_a_worker_mid_sweep_loses_no_run(tools, tmp_path):
    sweep = sweep_of(20.0)
    c, cluster = runner.make_client(workers=2)  # its own: this test kills one of its workers
    killed: dict = {}
    seen = []

    def kill_one(row, client):
        seen.append(row["key"])
        if killed or len(seen) < 10:
            return
        # A worker that is running a task right now.
        busy = {w: ks for w, ks in client.processing().items() if ks}
        if not busy:
            return
        addr, keys = next(iter(busy.items()))
        pid = client.run(os.getpid, workers=[addr])[addr]
        os.kill(pid, signal.SIGKILL)
        killed.update(addr=addr, pid=pid, keys=list(keys), after=len(seen))
        print(f"killed worker {addr} (pid {pid}) after {len(seen)} rows, running {keys}")

    try:
        out = runner.run_sweep(
            sweep,
            tmp_path / "runs.csv",
            client=c,
            progress=False,
            on_row=kill_one,
            **{k: tools[k] for k in ("cosim", "controller", "leg")},
        )
        assert killed, "no worker was busy to be killed"
        assert killed["after"] < 60 and killed["keys"]
        # The nanny restarted it: two workers again, one of them new.
        deadline = time.time() + 30
        while len(c.nthreads()) < 2 and time.time() < deadline:
            time.sleep(0.1)
        assert killed["addr"] not in c.nthreads()
    finally:
        c.close()
        cluster.close()
    assert out.complete and out.ran == 60 and out.failed == 0
    _, rows = table.read(tmp_path / "runs.csv")
    assert sorted(r["key"] for r in rows) == sorted(r.key for r in sweep.runs)
    ref = reference(tools, rows, 20.0, tmp_path / "ref")
    # The runs that were on the killed worker included.
    for r in rows:
        assert_row_is(r, ref[r["key"]])


def _data_rows(path: Path) -> int:
    return len(table.read(path)[1]) if path.exists() else 0


def test_an_interrupted_sweep_resumes_with_only_the_missing_runs(tools, tmp_path):
    # Longer runs, so the interrupt lands mid-sweep.
    sweep_file = tmp_path / "test60.toml"
    sweep_file.write_text(SWEEP.format(stop=40.0))
    out_dir = tmp_path / "out"
    cmd = [
        sys.executable,
        "-m",
        "rehab_sweep",
        "run",
        str(sweep_file),
        "--out",
        str(out_dir),
        "--workers",
        "2",
        "--no-progress",
        "--no-report",
        "--cosim",
        tools["cosim"],
        "--controller",
        tools["controller"],
        "--leg",
        tools["leg"],
    ]
    csv = out_dir / "runs.csv"
    # In a session of its own, so the Ctrl-C below goes to its whole process group (the
    # LocalCluster's workers and their runs too), as a terminal's does.
    first = subprocess.Popen(cmd, stderr=subprocess.PIPE, text=True, start_new_session=True)
    stderr: list[str] = []
    reader = threading.Thread(target=lambda: stderr.extend(first.stderr), daemon=True)
    reader.start()
    deadline = time.time() + 120
    while _data_rows(csv) < 12 and time.time() < deadline and first.poll() is None:
        time.sleep(0.02)
    os.killpg(first.pid, signal.SIGINT)  # Ctrl-C
    assert first.wait(timeout=120) == 130, "".join(stderr)
    reader.join(timeout=10)
    assert "interrupted" in "".join(stderr)
    # The client alone handled it: no worker died of it.
    assert "Traceback" not in "".join(stderr), "".join(stderr)

    _, partial = table.read(csv)
    done = {r["key"]: r for r in partial if r["status"] == "ok"}
    assert 12 <= len(done) < 60, f"{len(done)} runs done before the interrupt"

    second = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert second.returncode == 0, second.stderr
    assert f"{len(done)} already in" in second.stderr, second.stderr
    assert f"running {60 - len(done)}" in second.stderr, second.stderr

    _, rows = table.read(csv)
    assert sorted(r["key"] for r in rows) == sorted(r.key for r in sweep_of(40.0).runs)
    by_key = {r["key"]: r for r in rows}
    # The runs done before the interrupt were not run again: their rows, wall time included,
    # are exactly as the first sweep wrote them.
    for key, r in done.items():
        assert by_key[key] == r
    ref = reference(tools, rows, 40.0, tmp_path / "ref")
    for r in rows:
        assert_row_is(r, ref[r["key"]])

    # A third run has nothing left to do.
    third = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert third.returncode == 0 and "running 0" in third.stderr, third.stderr


def test_a_heartbeat_that_meets_the_closed_scheduler_is_not_logged():
    import logging

    from distributed.comm.core import CommClosedError

    from rehab_sweep.runner import _heartbeat_at_shutdown

    def record(message, exc):
        info = (type(exc), exc, None) if exc else None
        return logging.LogRecord("distributed.worker", logging.ERROR, "w.py", 1, message, (), info)

    closed = CommClosedError("in <TCP (closed) ConnectionPool.heartbeat_worker>: Stream is closed")
    assert not _heartbeat_at_shutdown(
        record("Failed to communicate with scheduler during heartbeat.", closed)
    )
    # anything else still reaches the log
    assert _heartbeat_at_shutdown(record("Failed to communicate with scheduler during heartbeat.", OSError("x")))
    assert _heartbeat_at_shutdown(record("Compute Failed", closed))
    assert _heartbeat_at_shutdown(record("a plain error", None))
