"""The two FMUs in OSP libcosim (libcosimpy), an importer independent of fmpy and of ours:
RehabSystem.ssp as it ships, with and without a step size, and the two FMUs coupled by the
contract's names.

What libcosim does (libcosimpy 0.0.6): time is int64 nanoseconds; its fixed-step algorithm is
Jacobi (every simulator steps on the values of the last communication point); before the first
step it runs the FMUs' initialization with the connections applied, so the controller's first
step sees the leg's initial state (unlike fmpy's SSP master, which starts every connector at 0).
Coupled so, the leg applies each command one step later than in the contract's Gauss-Seidel
loop; the stop's position hold keeps the leg at q0 all the same, so the exit from the initial
stop comes where the Gauss-Seidel run has it (4.437 s, stamped with the step's end), and the
later switches within a few ms of where that run has them.
"""

import signal
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description
from libcosimpy.CosimEnums import CosimExecutionState
from libcosimpy.CosimExecution import CosimExecution

import cosim_libcosim as lc
from conftest import STEP, built, first_exit, segments

STOP = 280.0
STEPS = int(round(STOP / STEP))
WATCH = [
    ("RehabController", "mode"),
    ("RehabController", "beta"),
    ("RehabController", "e_norm"),
    ("Leg2Dof", "q1"),
    ("Leg2Dof", "q2"),
]


def run_paper(run):
    """The whole paper run; (samples, what simulate_until answered, the status after it)."""
    run.observe(WATCH, STEPS)
    ok = run.execution.simulate_until(lc.ns(STOP))
    return run.samples(STEPS), ok, run.execution.status()


@pytest.fixture(scope="module")
def ssp_run():
    return run_paper(lc.from_ssp(built("RehabSystem.ssp")))


@pytest.fixture(scope="module")
def ssp_run_with_step():
    return run_paper(lc.from_ssp(built("RehabSystem.ssp"), step_size=STEP))


@pytest.fixture(scope="module")
def contract_run():
    return run_paper(
        lc.by_contract(built("RehabController.fmu"), built("Leg2Dof.fmu"), STEP)
    )


def switch_times(time, mode):
    return [s[1] for s in segments(time, mode)[1:]]


def check_paper_run(samples, ok, status, rust_paper):
    assert ok, lc.last_error()
    assert CosimExecutionState(status.state) == CosimExecutionState.STOPPED
    assert status.current_time == lc.ns(STOP)  # exactly 280 s in integer nanoseconds
    t = samples["time"]
    # one sample per step, at its end: h, 2h, ..., 280 s
    assert len(t) == STEPS and t[0] == STEP and t[-1] == STOP
    mode = samples["RehabController.mode"]
    segs = segments(t, mode)
    assert [s[0] for s in segs] == [0, 1, 2, 1, 2, 0], segs
    exit_t = first_exit(t, samples["RehabController.beta"])
    assert abs(exit_t - 4.435) <= 0.02, exit_t
    # the controller's first step saw the leg's initial state, as in the Gauss-Seidel run, not
    # q = (0, 0) as in fmpy's SSP master
    names, gs, _ = rust_paper
    e0 = gs[0, names.index("e_norm")]
    assert samples["RehabController.e_norm"][0] == pytest.approx(e0, abs=1e-12)
    # after the exit the switches come within 20 ms of where the Gauss-Seidel run has them
    ours = switch_times(t, mode)[1:]
    theirs = switch_times(gs[:, 0], gs[:, names.index("mode")])[1:]
    assert np.allclose(ours, theirs, atol=0.02), (ours, theirs)
    return exit_t, ours


def test_the_ssp_runs_with_the_step_size_of_its_annotation(ssp_run, rust_paper):
    exit_t, switches = check_paper_run(*ssp_run, rust_paper)
    print(f"libcosim, RehabSystem.ssp: exit {exit_t:.3f} s, switches {switches}")


def test_the_ssp_runs_with_a_step_size_passed_in(ssp_run, ssp_run_with_step, rust_paper):
    check_paper_run(*ssp_run_with_step, rust_paper)
    # the annotation's step is the one passed: the same run
    for k, v in ssp_run[0].items():
        assert np.array_equal(v, ssp_run_with_step[0][k]), k


def test_coupled_by_the_contract_names_it_is_the_ssp_run(contract_run, ssp_run, rust_paper):
    exit_t, switches = check_paper_run(*contract_run, rust_paper)
    print(f"libcosim, coupled by name: exit {exit_t:.3f} s, switches {switches}")
    for k, v in ssp_run[0].items():
        assert np.array_equal(v, contract_run[0][k]), k


def test_the_leg_follows_the_gauss_seidel_run_within_a_few_mrad(contract_run, rust_paper):
    names, gs, _ = rust_paper
    samples = contract_run[0]
    k = np.round(gs[:, 0] / STEP).astype(int)
    window = (gs[:, 0] > 20.0) & (gs[:, 0] < 270.0)
    for j in ("q1", "q2"):
        # the sample at k·h is the leg's state at k·h, the one paper.csv has in its row at k·h
        diff = np.abs(samples[f"Leg2Dof.{j}"][k - 1][window] - gs[window, names.index(j)])
        # Jacobi is not Gauss-Seidel: close to it, not equal
        assert 1e-6 < diff.max() < 0.01, (j, diff.max())


def test_libcosim_sees_the_variables_as_the_model_description_declares_them():
    run = lc.by_contract(built("RehabController.fmu"), built("Leg2Dof.fmu"), STEP)
    kinds = {"input": 0, "parameter": 1, "output": 2, "calculatedParameter": 3, "local": 4}
    types = {"Real": 0, "Integer": 1, "String": 2, "Boolean": 3}
    for slave in ("RehabController", "Leg2Dof"):
        md = read_model_description(str(built(f"{slave}.fmu")))
        seen = run.variables[slave]
        assert set(seen) == {v.name for v in md.modelVariables}
        for v in md.modelVariables:
            got = seen[v.name]
            assert got.reference == v.valueReference, v.name
            assert got.causality == kinds[v.causality], v.name
            assert got.type == types[v.type], v.name
    # what libcosim does not expose: FMU states. libcosimpy 0.0.6 has no call that saves,
    # restores or serializes a simulator's state, so canGetAndSetFMUstate and
    # canSerializeFMUstate (both true in the model descriptions) go unused through it.
    public = [m for m in dir(CosimExecution) if not m.startswith("_")]
    assert not [m for m in public if "state" in m.lower()], public


@pytest.mark.parametrize("step_size", [20.0, 11.0])
def test_a_step_longer_than_the_task_period_fails_the_execution(step_size):
    run = lc.by_contract(built("RehabController.fmu"), built("Leg2Dof.fmu"), step_size)
    assert not run.execution.step()
    status = run.execution.status()
    assert CosimExecutionState(status.state) == CosimExecutionState.ERROR
    assert status.current_time == 0  # no step was taken
    message = lc.last_error()
    assert "RehabController" in message, message
    assert f"communicationStepSize = {step_size:g} s exceeds the task period T = 10 s" in (
        message
    )


def test_a_step_of_one_nanosecond_is_taken():
    run = lc.by_contract(built("RehabController.fmu"), built("Leg2Dof.fmu"), 1e-9)
    assert run.execution.step(3), lc.last_error()
    assert run.execution.status().current_time == 3


@pytest.mark.parametrize("step_ns", [0, -1_000_000])
def test_a_step_that_is_not_positive_is_refused_before_libcosim(step_ns):
    with pytest.raises(AssertionError, match="positive"):
        CosimExecution.from_step_size(step_size=step_ns)


def test_a_step_size_in_seconds_leaves_libcosimpy_without_an_execution():
    """libcosimpy checks the step it is given (1e-3 > 0) but passes it on truncated to whole
    nanoseconds: libcosim refuses a step of 0 ns and returns no execution, libcosimpy wraps
    the NULL without a word, and the first use of it crashes the host (run in a child)."""
    code = (
        "from libcosimpy.CosimExecution import CosimExecution\n"
        "from libcosimpy._internal import get_last_error_message as m\n"
        "ex = CosimExecution.from_step_size(step_size=1e-3)\n"
        "print('execution:', bool(ex._CosimExecution__ptr), m(), flush=True)\n"
        "ex.num_slaves()\n"
        "print('survived', flush=True)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "execution: False" in r.stdout, (r.stdout, r.stderr[-2000:])
    assert "baseStepSize.count() > 0" in r.stdout
    assert "survived" not in r.stdout
    assert r.returncode == -signal.SIGSEGV, r.returncode
