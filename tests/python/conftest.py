"""Shared pieces of the fmpy tests: where the build puts things, the Rust harness's paper run,
the fmpy master of examples/cosim_fmpy.py, and the pythonfmu-built legs."""

import fcntl
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = (ROOT / os.environ.get("CARGO_TARGET_DIR", "target")).resolve() / "fmu"
STEP = 1e-3

sys.path.insert(0, str(ROOT / "examples"))
sys.path.insert(0, str(ROOT / "scripts"))
import cosim_fmpy  # noqa: E402  (the example is the master the tests use)

MAIN = ["cargo", "run", "--release", "--quiet", "-p", "fmu-build", "--", "--figures"]


@pytest.fixture(scope="session", autouse=True)
def main_command():
    """The main command with the figures flag, once per session: everything the tests look at
    in target/fmu (the FMUs, the paper run, its figures, the SSP, the cross-check files) comes
    from this run. REHAB_FMU_SKIP_BUILD=1 uses what target/fmu already holds.

    Under pytest-xdist (`-n 2`) each worker has its own session: the first to take the lock
    runs the main command and marks target/fmu with the run's id, the others wait on the lock
    and find the mark, so the command runs once and no test reads an archive being written."""
    if os.environ.get("REHAB_FMU_SKIP_BUILD") == "1":
        return
    run_id = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    FMU_DIR.mkdir(parents=True, exist_ok=True)
    mark = FMU_DIR / ".pytest-main-command"
    with open(FMU_DIR / ".pytest-main-command.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if run_id is not None and mark.exists() and mark.read_text() == run_id:
            return
        r = subprocess.run(MAIN, cwd=ROOT, capture_output=True, text=True)
        if r.returncode != 0:
            pytest.fail(f"{' '.join(MAIN)} failed:\n{r.stderr[-4000:]}")
        mark.write_text(run_id or "")


def built(name):
    """A file the main command wrote into target/fmu."""
    path = FMU_DIR / name
    if not path.exists():
        pytest.fail(f"{path} is missing: `{' '.join(MAIN)}` did not write it")
    return path


def load_csv(path):
    """(column names, rows as a float array) of a CSV with a header line."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    return names, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def slave(name, **params):
    return cosim_fmpy.Slave(str(built(f"{name}.fmu")), params=params)


def first_exit(time, beta):
    """The first time β < 1: the controller leaves safety-stop."""
    below = np.nonzero(np.asarray(beta) < 1.0)[0]
    assert below.size, "the controller never leaves safety-stop"
    return float(np.asarray(time)[below[0]])


def segments(time, mode):
    """[mode, start, end] of each stretch of one mode."""
    out = []
    for t, m in zip(time, mode):
        if not out or out[-1][0] != int(m):
            out.append([int(m), float(t), float(t)])
        out[-1][2] = float(t)
    return out


@pytest.fixture(scope="session")
def rust_paper():
    """The main command's paper run (target/fmu/paper.csv): names, rows, every how many steps."""
    names, rows = load_csv(built("paper.csv"))
    every = int(round((rows[1, 0] - rows[0, 0]) / STEP))
    return names, rows, every


@pytest.fixture(scope="session")
def fmpy_paper(rust_paper):
    """The same run through fmpy's FMU2Slave, recording the same columns at the same rows."""
    names, rows, every = rust_paper
    stop = rows[-1, 0] + every * STEP
    ctrl, leg = slave("RehabController"), slave("Leg2Dof")
    got_names, got = cosim_fmpy.cosimulate(
        ctrl, leg, stop, STEP, record=names[1:], every=every
    )
    ctrl.close()
    leg.close()
    return got_names, np.array(got)


@pytest.fixture(scope="session")
def foreign_legs(tmp_path_factory):
    """PyLeg.fmu and RenamedLeg.fmu, built here with pythonfmu from tests/python/foreign_leg."""
    src = pathlib.Path(__file__).parent / "foreign_leg"
    out = tmp_path_factory.mktemp("pythonfmu")
    for script, extra in (("pyleg.py", []), ("renamed_leg.py", ["pyleg.py"])):
        subprocess.run(
            [
                sys.executable,
                "-m",
                "pythonfmu",
                "build",
                "-f",
                script,
                *extra,
                "-d",
                str(out),
            ],
            cwd=src,
            check=True,
        )
    return {"PyLeg": out / "PyLeg.fmu", "RenamedLeg": out / "RenamedLeg.fmu"}


# the containers' fixtures (tests/python/containers.py), for every test module here
from containers import (  # noqa: E402, F401
    parallel_container,
    sequential_container,
    ssp_container,
)
