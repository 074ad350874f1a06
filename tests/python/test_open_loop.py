"""RehabController alone, open loop, with fmpy.simulate_fmu from an input CSV (the leg held
still at q0, F_h = 0), and the FMI cross-check files the build writes for that run:
fmus/2.0/cs/linux64/rehab-fmu/<version>/RehabController/{RehabController.fmu, _in.csv,
_ref.csv, _ref.opt, ReadMe.txt}. Re-simulating with fmpy reproduces _ref.csv."""

import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_csv, read_ref_opt_file

from conftest import FMU_DIR, built, first_exit


@pytest.fixture(scope="module")
def xc():
    """The cross-check directory of the controller."""
    dirs = sorted(
        (
            FMU_DIR / "cross-check" / "fmus" / "2.0" / "cs" / "linux64" / "rehab-fmu"
        ).glob("*/RehabController")
    )
    if not dirs:
        built("cross-check/fmus/2.0/cs/linux64/rehab-fmu")
    assert len(dirs) == 1, dirs
    return dirs[0]


@pytest.fixture(scope="module")
def run(xc):
    """fmpy's simulate_fmu of the cross-check FMU, every communication step, as _ref.opt says."""
    opt = read_ref_opt_file(str(xc / "RehabController_ref.opt"))
    ref = read_csv(str(xc / "RehabController_ref.csv"))
    result = simulate_fmu(
        str(xc / "RehabController.fmu"),
        start_time=opt["StartTime"],
        stop_time=opt["StopTime"],
        output_interval=opt[
            "StepSize"
        ],  # for Co-Simulation fmpy steps at the output interval
        input=read_csv(str(xc / "RehabController_in.csv")),
        output=list(ref.dtype.names[1:]),
    )
    return opt, ref, result


def test_the_input_csv_holds_the_leg_still_at_q0(xc):
    md = read_model_description(str(xc / "RehabController.fmu"))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    names, first = (xc / "RehabController_in.csv").read_text().splitlines()[:2]
    assert names.split(",") == ['"time"'] + [f'"{n}"' for n in inputs]
    inp = read_csv(str(xc / "RehabController_in.csv"))
    for row in inp:
        assert row["q1"] == pytest.approx(7 * math.pi / 36, abs=1e-15)
        assert row["q2"] == pytest.approx(-13 * math.pi / 36, abs=1e-15)
        for n in ("dq1", "dq2", "Fh_x", "Fh_y", "resume"):
            assert row[n] == 0.0


def test_simulate_fmu_leaves_safety_stop_at_4_435_s(run):
    _, _, res = run
    # fmpy labels a step's outputs with its end: the command computed at t shows at t + h
    exit_t = first_exit(res["time"], res["beta"]) - 1e-3
    assert abs(exit_t - 4.435) <= 0.01, exit_t
    stop = res["time"] < exit_t
    assert np.all(res["mode"][stop] == 0)
    # in the stop the leg is held with the holding torque of q0 (Eq 55's G(q0))
    assert np.ptp(res["tau1"][stop]) < 1e-12 and np.ptp(res["tau2"][stop]) < 1e-12
    assert res["tau1"][0] == pytest.approx(78.6159, abs=1e-3)
    assert np.any(res["mode"][~stop] == 1)


def test_the_cross_check_files_follow_the_rules(xc):
    opt = read_ref_opt_file(str(xc / "RehabController_ref.opt"))
    assert (opt["StartTime"], opt["StopTime"], opt["StepSize"]) == (0.0, 10.0, 0.001)
    text = (xc / "RehabController_ref.csv").read_text()
    header = text.splitlines()[0].split(",")
    assert header[0] == '"time"' and all(
        h.startswith('"') and h.endswith('"') for h in header
    )
    assert len(header) - 1 <= 10  # the rules recommend at most ten variables
    assert len(text.encode()) < 1024**2  # and at most 1 MB
    ref = read_csv(str(xc / "RehabController_ref.csv"))
    assert ref["time"][0] == opt["StartTime"] and ref["time"][-1] == opt["StopTime"]
    md = read_model_description(str(xc / "RehabController.fmu"))
    outputs = {v.name for v in md.modelVariables if v.causality == "output"}
    assert set(ref.dtype.names[1:]) <= outputs
    assert (xc / "ReadMe.txt").is_file()
    # the FMU there is the one the build packaged
    assert (xc / "RehabController.fmu").read_bytes() == built(
        "RehabController.fmu"
    ).read_bytes()


def test_re_simulating_with_fmpy_reproduces_the_reference(run):
    opt, ref, res = run
    idx = np.round((ref["time"] - opt["StartTime"]) / opt["StepSize"]).astype(int)
    assert np.array_equal(res["time"][idx], ref["time"])
    for name in ref.dtype.names[1:]:
        # same binary, constant inputs: equal up to fmpy's step sizes t(k+1) - t(k)
        worst = np.abs(res[name][idx] - ref[name]).max()
        assert worst <= 1e-9, (name, worst)
    # not trivially equal: the reference shows the exit and the controller at work
    assert set(np.unique(ref["mode"])) == {0, 1}
    assert np.ptp(ref["tau1"]) > 1.0
