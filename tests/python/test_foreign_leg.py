"""RehabController against a leg that another tool built: PyLeg (foreign_leg/pyleg.py), made
here with pythonfmu from the contract and the paper's equations alone, with its own integrator
(Heun) and its own patient (a spring-damper pulling the foot to the target).

How long, and why that is enough: the pythonfmu FMU runs Python at every step, so the runs are
short. 8 s covers the initial safety-stop and its exit at 4.435 s with β's 2 s cos² exit. The
comparison over the passive patient runs 20 s: the initial stop, the exit, robot-dominant
assistance to 10 s, the first cycle evaluation and the switch to patient-dominant (10.85 s,
α smoothed over 1.7 s) and seven seconds of steady patient-dominant motion. After that the
passive run exercises nothing new (test_the_passive_run_has_nothing_new_after_20_s): the mode,
α, β, L and the learned terms stay as they are and every cycle repeats the same motion.

The tolerance: both legs integrate the same Eq 55 with the same held inputs, so they differ by
the integrators' truncation error only. Leg2Dof's RK4 at 0.25 ms is exact to ~1e-12; PyLeg's
Heun at 0.1 ms leaves a few 1e-8 rad over 20 s. We allow 1e-6 rad (rad/s): 25 times that, and
check that the residual *is* the integrator's: halving PyLeg's sub-step divides it by four, as
a second-order method must (a modelling difference would not shrink). The tolerance is tight:
patient-dominant mode has no position feedback, so a small torque error drifts the leg, and a
0.1 % heavier calf moves the passive run by about 0.15 rad.
"""

import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description

import cosim_fmpy
from conftest import ROOT, STEP, built, first_exit, load_csv, segments, slave

TOL = 1e-6  # rad and rad/s, see above
RECORD = [
    "mode",
    "alpha",
    "beta",
    "e_norm",
    "q1",
    "q2",
    "dq1",
    "dq2",
    "Fh_x",
    "Fh_y",
    "tau1",
    "tau2",
]


def run(leg, stop, **leg_params):
    """Co-simulate the controller with `leg` (a path or a built FMU's name); every step."""
    ctrl = slave("RehabController")
    if isinstance(leg, str):
        leg_slave = slave(leg, **leg_params)
    else:
        leg_slave = cosim_fmpy.Slave(str(leg), params=leg_params)
    names, rows = cosim_fmpy.cosimulate(ctrl, leg_slave, stop, STEP, record=RECORD)
    ctrl.close()
    leg_slave.close()
    rows = np.array(rows)
    return {n: rows[:, i] for i, n in enumerate(names)}


def worst(a, b, cols):
    return max(np.abs(a[c] - b[c]).max() for c in cols)


@pytest.fixture(scope="module")
def passive_runs(foreign_legs):
    return {
        "Leg2Dof": run("Leg2Dof", 20.0, scenario="passive"),
        "PyLeg": run(foreign_legs["PyLeg"], 20.0, k_p=0.0, d_p=0.0),
        "PyLeg, half the sub-step": run(
            foreign_legs["PyLeg"], 20.0, k_p=0.0, d_p=0.0, substeps=20
        ),
    }


def test_pyleg_is_built_by_pythonfmu_to_the_contract(foreign_legs):
    md = read_model_description(str(foreign_legs["PyLeg"]))
    assert md.generationTool.startswith("PythonFMU")
    var = {v.name: v for v in md.modelVariables}
    for n in cosim_fmpy.CONTROLLER_TO_LEG:
        assert var[n].causality == "input", n
    for n in cosim_fmpy.LEG_TO_CONTROLLER + ["x", "y"]:
        assert var[n].causality == "output", n
    # its inputs start at the holding torque of q0, computed its own way
    assert float(var["tau1"].start) == pytest.approx(78.61591142424116, abs=1e-9)
    assert float(var["tau2"].start) == pytest.approx(27.186269475601097, abs=1e-9)


def test_leaves_safety_stop_at_4_435_s_with_pylegs_own_patient(foreign_legs):
    r = run(
        foreign_legs["PyLeg"], 8.0
    )  # its default patient: k_p = 30 N/m, d_p = 3 N.s/m
    exit_t = first_exit(r["time"], r["beta"])
    assert abs(exit_t - 4.435) <= 0.01, exit_t
    stop = r["time"] < exit_t
    # the patient pulls during the stop, the controller neutralises it: the leg stays still
    assert np.hypot(r["Fh_x"], r["Fh_y"])[stop].max() > 1.0
    assert np.abs(r["dq1"][stop]).max() < 1e-9 and np.abs(r["dq2"][stop]).max() < 1e-9
    assert [s[0] for s in segments(r["time"], r["mode"])] == [0, 1]


def test_passive_patient_tracks_the_leg2dof_run(passive_runs):
    ref, py = passive_runs["Leg2Dof"], passive_runs["PyLeg"]
    assert segments(ref["time"], ref["mode"]) == segments(py["time"], py["mode"])
    assert [s[0] for s in segments(py["time"], py["mode"])] == [0, 1, 2]
    dq, ddq = worst(ref, py, ["q1", "q2"]), worst(ref, py, ["dq1", "dq2"])
    assert dq <= TOL and ddq <= TOL, (dq, ddq)
    # the run moves the leg through its whole cycle
    assert np.ptp(py["q2"]) > 0.5


def test_the_difference_is_pylegs_integration_error(passive_runs):
    ref = passive_runs["Leg2Dof"]
    e10 = worst(ref, passive_runs["PyLeg"], ["q1", "q2"])
    e20 = worst(ref, passive_runs["PyLeg, half the sub-step"], ["q1", "q2"])
    # Heun is second order: half the sub-step, a quarter of the error
    assert 0.15 < e20 / e10 < 0.4, (e10, e20)


def test_the_tolerance_would_catch_a_modelling_difference(passive_runs):
    # A calf 0.1 % heavier than the controller's model. The estimated model absorbs most of
    # it (the paper's law, adapt = false, moves the run by 0.15 rad), yet what is left is
    # still well above the tolerance.
    heavier = run("Leg2Dof", 20.0, scenario="passive", m2=8.0 * 1.001)
    assert worst(passive_runs["Leg2Dof"], heavier, ["q1", "q2"]) > 10 * TOL


def test_the_passive_run_has_nothing_new_after_20_s():
    """Over all 280 s, past 20 s the passive run stays patient-dominant with α = β = 0 and the
    same L, K, D and τ_c magnitudes cycle after cycle: every cycle repeats the last."""
    ctrl, leg = slave("RehabController"), slave("Leg2Dof", scenario="passive")
    rec = [
        "mode",
        "alpha",
        "beta",
        "eta",
        "gamma",
        "lambda_min_L",
        "lambda_max_L",
        "K_norm",
        "D_norm",
        "cycle",
    ]
    names, rows = cosim_fmpy.cosimulate(ctrl, leg, 280.0, STEP, record=rec, every=10)
    ctrl.close()
    leg.close()
    r = np.array(rows)
    col = {n: r[:, i] for i, n in enumerate(names)}
    late = col["time"] >= 20.0
    assert np.all(col["mode"][late] == 2)
    for n in ("alpha", "beta", "eta", "gamma", "lambda_min_L", "lambda_max_L"):
        assert np.ptp(col[n][late]) == 0.0, n
    # the learned terms hold from cycle to cycle: cycle 3's values equal cycle 28's
    for n in ("K_norm", "D_norm"):
        c3, c28 = col[n][col["cycle"] == 3], col[n][col["cycle"] == 28]
        assert np.allclose(c3, c28, atol=1e-12), n


def test_the_example_couples_a_leg_with_other_names(foreign_legs, tmp_path):
    leg = str(foreign_legs["RenamedLeg"])
    example = str(ROOT / "examples" / "cosim_fmpy.py")
    ctrl = str(built("RehabController.fmu"))
    out_csv, out_png = tmp_path / "run.csv", tmp_path / "run.png"
    # without the names mapped the example says what is missing and how to fix it
    fail = subprocess.run(
        [sys.executable, example, ctrl, leg, "--stop", "1"],
        capture_output=True,
        text=True,
    )
    assert fail.returncode != 0 and "--map" in fail.stderr
    renamed = {
        "tau1": "hip_torque",
        "tau2": "knee_torque",
        "q_des1": "hip_target",
        "q_des2": "knee_target",
        "dq_des1": "hip_target_speed",
        "dq_des2": "knee_target_speed",
        "q1": "hip_angle",
        "q2": "knee_angle",
        "dq1": "hip_speed",
        "dq2": "knee_speed",
        "Fh_x": "force_x",
        "Fh_y": "force_y",
    }
    maps = [a for c, own in renamed.items() for a in ("--map", f"{c}={own}")]
    args = [
        sys.executable,
        example,
        ctrl,
        leg,
        "--stop",
        "6",
        "--every",
        "1",
        "--csv",
        str(out_csv),
        "--png",
        str(out_png),
    ]
    subprocess.run(
        args + maps + ["--leg-set", "k_p=0", "--leg-set", "d_p=0"], check=True
    )
    names, rows = load_csv(out_csv)
    assert names == ["time"] + cosim_fmpy.RECORD
    exit_t = first_exit(rows[:, 0], rows[:, names.index("beta")])
    assert abs(exit_t - 4.435) <= 0.01, exit_t
    assert out_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
