"""Shared by the sweep tests: the rehab-cosim binary and the packaged FMUs (the test command
builds them first), an independent one-by-one reference, and a two-worker LocalCluster."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from rehab_sweep import runner

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def tools(tmp_path_factory) -> dict[str, str]:
    """Copies of the binary and the FMUs, taken once: every test, and every reference run,
    uses the same build even if target/ is rebuilt while the tests run."""
    try:
        found = {
            "cosim": runner.find_cosim(),
            "controller": runner.find_fmu("RehabController"),
            "leg": runner.find_fmu("Leg2Dof"),
        }
    except FileNotFoundError as e:
        pytest.fail(f"{e} (the test command builds them before the Python tests)")
    snapshot = tmp_path_factory.mktemp("tools")
    return {k: str(shutil.copy2(p, snapshot / Path(p).name)) for k, p in found.items()}


def _toml_float(x: float) -> str:
    return repr(float(x))


def one_by_one(tools: dict[str, str], row: dict, head: str, tail: str, tmp: Path) -> dict:
    """Run a table row's parameters through rehab-cosim directly, the way a person would:
    the patient written into a scenario file of its own, every parameter as --set. Built from
    the row's columns alone, so it also checks that the columns say what produced the row."""
    f = tmp / f"patient-{row['key']}.toml"
    patient = ", ".join(f"{k} = {_toml_float(row[k])}" for k in ("k_h", "d_h", "f_par", "f_ort"))
    # `head`: the scenario's top-level keys; `tail`: its [[pushes]] / [[cycles]] tables.
    f.write_text(f'name = "reference"\n{head}\npatient = {{ {patient} }}\n{tail}')
    cmd = [
        tools["cosim"],
        "--controller",
        tools["controller"],
        "--leg",
        tools["leg"],
        "--stop",
        str(row["stop"]),
        "--set",
        f"leg.scenario={f}",
    ]
    for col, v in row.items():
        if col.startswith("controller.") or col.startswith("leg."):
            cmd += ["--set", f"{col}={v}"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def assert_row_is(row: dict, s: dict) -> None:
    """A table row (strings, as read back from the CSV) holds exactly the summary `s`."""
    assert row["status"] == "ok", row["error"]
    for k in ("safety_stop_count", "mode_switches", "cycles", "steps", "supervisor_stop_count"):
        assert int(row[k]) == s[k], k
    for k in (
        "safety_stop_s",
        "initial_stop_s",
        "rms_e",
        "peak_tau",
        "peak_tau_t",
        "supervisor_stop_s",
    ):
        assert float(row[k]) == s[k], (k, row[k], s[k])
    assert (float(row["first_stop_t"]) if row["first_stop_t"] else None) == s["first_stop_t"]
    for m in ("safety_stop", "robot_dominant", "patient_dominant", "other"):
        assert float(row[f"share_{m}"]) == s["mode_share"][m], m
    assert json.loads(row["rms_e_per_cycle"]) == s["rms_e_per_cycle"]
    assert int(row["stopped"]) == int(s["safety_stop_count"] > 0)


@pytest.fixture(scope="module")
def client():
    """A LocalCluster of two single-threaded worker processes, shared by a module's tests."""

    c, cluster = runner.make_client(workers=2)
    yield c
    c.close()
    cluster.close()
