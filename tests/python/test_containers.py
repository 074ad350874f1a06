"""The closed loop as an FMU container (fmu-manipulation-toolbox), run by fmpy.simulate_fmu:
built from the two FMUs (sequential, parallel, parallel on threads) and from RehabSystem.ssp.

What the toolbox's container does (fmu-manipulation-toolbox 2.0): it initializes the embedded
FMUs one by one without passing values round the loop (it warns so when it builds), so in
initialization the controller reads q = (0, 0), the connectors' zero, outside the joint range:
the container's first row has the supervisor flag set and the command for the controller's last
trusted posture, its start value q0 (|e| = |q_d(0) - q0|, the holding torque of q0 with no
patient force); the leg starts from its own q0. From the first step on the links carry the real
values. Sequential mode steps the controller, then the leg on the command just computed: the
contract's Gauss-Seidel loop, so it reproduces paper.csv exactly (the controller's command
computed over the first step is the one for the leg's q0, as in the contract). Parallel mode is
Jacobi, and the leg's first step applies the command of the initialization, the holding torque
of q0: the stop's position hold keeps the leg within a milliradian of q0 although every command
arrives a step late, the exit from the initial stop comes within 10 ms of 4.435 s, and the later
switches where the Gauss-Seidel run has them.

fmpy.simulate_fmu writes a row at t = 0 (after initialization) and one after each step, at the
step's end: row k + 1 holds the controller's outputs of the step from t_k, which paper.csv has
in its row at t_k; the leg's outputs in row k are its state at t_k, as in paper.csv.
"""

import numpy as np
import pytest
from fmpy import read_model_description

from conftest import STEP, built, first_exit, segments
from containers import build_container, run_container

STOP = 280.0
CONTROLLER_OUT = ["mode", "cycle", "alpha", "beta", "e_norm", "tau1", "tau2"]
LEG_OUT = {"leg_q1": "q1", "leg_q2": "q2", "leg_dq1": "dq1", "leg_dq2": "dq2"}


@pytest.fixture(scope="module")
def sequential_run(sequential_container):
    return run_container(sequential_container, STOP)


@pytest.fixture(scope="module")
def parallel_run(parallel_container):
    return run_container(parallel_container, STOP)


def switch_times(time, mode):
    return [s[1] for s in segments(time, mode)[1:]]


def check_initialization_row(run, rust_paper):
    first = run[0]
    assert first["time"] == 0.0
    q0 = np.array([7 * np.pi / 36, -13 * np.pi / 36])
    qd0 = np.array([np.pi / 12, -np.pi / 3])
    assert first["e_norm"] == pytest.approx(np.linalg.norm(qd0 - q0), abs=1e-12)
    assert first["supervisor_stop"]
    # the holding torque of q0 for the controller's nominal model, F_h = 0
    m1 = m2 = 8.0
    l1, lc1, lc2, g = 0.5, 0.3, 0.4, 9.81
    c1, c12 = np.cos(q0[0]), np.cos(q0[0] + q0[1])
    g2 = m2 * lc2 * g * c12
    assert first["tau1"] == pytest.approx((m1 * lc1 + m2 * l1) * g * c1 + g2, abs=1e-9)
    assert first["tau2"] == pytest.approx(g2, abs=1e-9)
    names, gs, _ = rust_paper
    # the leg starts from its own initial state all the same
    assert first["leg_q1"] == gs[0, names.index("q1")]


def test_a_sequential_container_is_the_contract_loop(sequential_run, rust_paper):
    names, gs, every = rust_paper
    check_initialization_row(sequential_run, rust_paper)
    k = np.arange(len(gs)) * every
    assert sequential_run["time"][-1] == pytest.approx(STOP)
    for n in CONTROLLER_OUT:
        diff = np.abs(sequential_run[n][k + 1] - gs[:, names.index(n)])
        assert diff.max() <= 1e-9, (n, diff.max())
    for exposed, n in LEG_OUT.items():
        diff = np.abs(sequential_run[exposed][k] - gs[:, names.index(n)])
        assert diff.max() <= 1e-9, (n, diff.max())


def test_a_parallel_container_runs_the_paper_modes(parallel_run, rust_paper):
    names, gs, _ = rust_paper
    check_initialization_row(parallel_run, rust_paper)
    t, mode = parallel_run["time"], parallel_run["mode"]
    segs = segments(t, mode)
    assert [s[0] for s in segs] == [0, 1, 2, 1, 2, 0], segs
    # the exit, in paper.csv's time (the row's step started h earlier), within 10 ms of the
    # Gauss-Seidel run's: the hold kept the leg at q0 although each command arrives a step late
    exit_t = first_exit(t, parallel_run["beta"]) - STEP
    assert abs(exit_t - 4.435) <= 0.010, exit_t
    before = t - STEP < exit_t
    q = np.stack([parallel_run["leg_q1"], parallel_run["leg_q2"]], axis=1)
    drift = np.linalg.norm(q[before] - q[0], axis=1).max()
    assert drift <= 1e-3, drift
    ours = [s - STEP for s in switch_times(t, mode)[1:]]
    theirs = switch_times(gs[:, 0], gs[:, names.index("mode")])[1:]
    assert np.allclose(ours, theirs, atol=0.02), (ours, theirs)
    k = np.round(gs[:, 0] / STEP).astype(int)
    window = (gs[:, 0] > 20.0) & (gs[:, 0] < 270.0)
    for exposed, n in (("leg_q1", "q1"), ("leg_q2", "q2")):
        diff = np.abs(parallel_run[exposed][k][window] - gs[window, names.index(n)])
        assert 1e-6 < diff.max() < 0.01, (n, diff.max())  # Jacobi: close, not equal
    print(f"parallel container: exit {exit_t:.3f} s, switches {ours}")


def test_a_parallel_container_on_threads_is_the_same_run(tmp_path, parallel_run):
    container = build_container(tmp_path, sequential=False, mt=True, name="RehabLoopMt.fmu")
    run = run_container(container, 30.0)
    n = len(run)
    for name in run.dtype.names:
        assert np.array_equal(run[name], parallel_run[name][:n]), name


def test_a_container_from_the_ssp_is_the_parallel_one(ssp_container, parallel_run):
    md = read_model_description(str(ssp_container))
    # the toolbox takes an SSP's components and connections: the linked signals become the
    # container's locals, and nothing is an input or output of it
    causalities = {v.name: v.causality for v in md.modelVariables}
    assert {c for n, c in causalities.items() if n != "time"} == {"local"}
    linked = [f"leg2dof.{n}" for n in ("q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y")]
    linked += [f"rehabcontroller.{n}" for n in ("tau1", "tau2")]
    assert set(linked) <= set(causalities)
    run = run_container(ssp_container, STOP, output=linked)
    for n in linked:
        exposed = "leg_" + n.split(".")[1] if n.startswith("leg2dof") else n.split(".")[1]
        assert np.array_equal(run[n], parallel_run[exposed]), n
