"""The rehab-sweep command line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "small.toml"


def sweep_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "rehab_sweep", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_list_prints_one_line_per_run():
    done = sweep_cli("list", str(EXAMPLE))
    assert done.returncode == 0, done.stderr
    runs = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(runs) == 48 and "48 runs" in done.stderr
    assert {r["controller"]["a"] for r in runs} == {0.2, 0.2618, 0.35}
    assert len({r["key"] for r in runs}) == 48


def test_a_bad_description_or_tool_is_exit_2(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("stop = 1.0\n[population]\nk_x = 1.0\n")
    done = sweep_cli("run", str(bad), "--out", str(tmp_path / "o"))
    assert done.returncode == 2
    assert "unknown parameter(s) k_x" in done.stderr
    done = sweep_cli(
        "run", str(EXAMPLE), "--out", str(tmp_path / "o"), "--cosim", str(tmp_path / "nope")
    )
    assert done.returncode == 2 and "--cosim" in done.stderr and "not an executable" in done.stderr
    done = sweep_cli("report", str(tmp_path / "none.csv"))
    assert done.returncode == 2 and "no rows" in done.stderr


def test_run_then_report_from_the_command_line(tools, tmp_path):
    # The example, cut to 12 short runs, run in the default output directory.
    text = EXAMPLE.read_text().replace("size = 8", "size = 2").replace("stop = 30.0", "stop = 5.0")
    (tmp_path / "small.toml").write_text(text)
    done = sweep_cli(
        "run",
        "small.toml",
        "--workers",
        "2",
        "--cosim",
        tools["cosim"],
        "--controller",
        tools["controller"],
        "--leg",
        tools["leg"],
        cwd=tmp_path,
    )
    assert done.returncode == 0, done.stderr
    out = tmp_path / "small-results"
    assert "12 runs, ran 12 now (0 were done), 0 failed" in done.stderr
    assert "100%" in done.stderr  # the progress bar
    for png in ("stop_rate.png", "mode_shares.png", "rms_error.png", "peak_torque.png"):
        assert (out / png).stat().st_size > 10_000, png
        (out / png).unlink()
    done = sweep_cli("report", str(out / "runs.csv"))
    assert done.returncode == 0, done.stderr
    assert (out / "stop_rate.png").is_file()
