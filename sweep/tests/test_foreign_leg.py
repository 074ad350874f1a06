"""rehab-cosim couples the controller with a leg that another tool built: PyLeg, made with
pythonfmu from the interface contract alone (tests/python/foreign_leg), with its own integrator
and its own spring-damper patient and no `scenario` parameter."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

from rehab_sweep import bench, spec

PYLEG = Path(__file__).resolve().parents[2] / "tests" / "python" / "foreign_leg" / "pyleg.py"


@pytest.fixture(scope="module")
def pyleg(tmp_path_factory) -> Path:
    pytest.importorskip("pythonfmu")
    if not PYLEG.is_file():
        pytest.skip(f"{PYLEG} is not in this tree")
    out = tmp_path_factory.mktemp("pyleg")
    subprocess.run(
        [sys.executable, "-m", "pythonfmu", "build", "-f", PYLEG.name, "-d", str(out)],
        cwd=PYLEG.parent,
        check=True,
        capture_output=True,
    )
    return out / "PyLeg.fmu"


def python_host_env() -> dict[str, str]:
    """A pythonfmu binary runs Python inside its host: outside a Python process it needs the
    interpreter's library preloaded and this environment's packages on the path."""
    libdir = Path(sysconfig.get_config_var("LIBDIR") or "")
    names = [sysconfig.get_config_var(v) for v in ("LDLIBRARY", "INSTSONAME")]
    found = [libdir / n for n in names if n and n.endswith((".so", ".so.1.0"))]
    lib = next((p for p in found if p.is_file()), None)
    if lib is None:
        pytest.skip(f"this Python has no shared libpython in {libdir} to host a pythonfmu FMU")
    paths = [p for p in sys.path if p and "site-packages" in p]
    return {**os.environ, "LD_PRELOAD": str(lib), "PYTHONPATH": os.pathsep.join(paths)}


def cosim(tools, leg: str, stop: float, *sets: str) -> dict:
    cmd = [tools["cosim"], "--controller", tools["controller"], "--leg", leg, "--stop", str(stop)]
    for s in sets:
        cmd += ["--set", s]
    done = subprocess.run(cmd, capture_output=True, text=True, env=python_host_env())
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def test_rehab_cosim_runs_a_pythonfmu_leg_as_fmpy_does(tools, pyleg):
    s = cosim(tools, str(pyleg), 8.0)
    assert s["leg"] == "PyLeg"
    # With PyLeg's own patient the controller leaves the initial stop at 4.436 s, as with ours.
    assert s["initial_stop_s"] == 4.436 and s["safety_stop_count"] == 0
    # The same coupling through fmpy's FMU2Slave gives the same summary.
    run = spec.Run(0, 0, {}, {}, {}, 8.0, None, {}, key="pyleg")
    row = {
        "steps": s["steps"],
        "safety_stop_count": s["safety_stop_count"],
        "peak_tau": s["peak_tau"],
        "rms_e_per_cycle": s["rms_e_per_cycle"],
        **{f"share_{m}": v for m, v in s["mode_share"].items()},
    }
    assert bench.agree(bench.fmpy_run(run, tools["controller"], str(pyleg)), row) == []


def test_a_passive_pyleg_runs_as_the_passive_leg2dof(tools, pyleg):
    # Parameters reach the foreign FMU: k_p = d_p = 0 is PyLeg's passive patient.
    mine = cosim(tools, tools["leg"], 20.0, "leg.scenario=passive")
    theirs = cosim(tools, str(pyleg), 20.0, "leg.k_p=0", "leg.d_p=0")
    assert theirs["set"]["leg"] == {"k_p": "0", "d_p": "0"}
    for k in ("initial_stop_s", "safety_stop_count", "mode_switches", "cycles"):
        assert theirs[k] == mine[k], k
    # The two legs differ by PyLeg's integration error only (a few 1e-8 rad).
    for a, b in zip(theirs["rms_e_per_cycle"], mine["rms_e_per_cycle"], strict=True):
        assert abs(a - b) < 1e-6
    assert theirs["mode_share"]["patient_dominant"] > 0.3
