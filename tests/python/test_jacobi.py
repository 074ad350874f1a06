"""Jacobi coupling through fmpy's FMU2Slave: both FMUs step on the values of the previous
communication point, so the leg feels each command one step late (as containers in parallel
mode and OSP libcosim's fixed-step algorithm couple them). The stop's position hold keeps the
leg within a milliradian of q0 through the initial stop, and Eq 8's exit stays within 10 ms of
4.435 s, on the paper's leg and on one 20 % heavier than the controller's model."""

import numpy as np
import pytest

from conftest import STEP, first_exit, slave
import cosim_fmpy

NAMES = ["beta", "mode", "q1", "q2"]


def run(stop, controller=None, leg=None):
    ctrl = slave("RehabController", **(controller or {}))
    leg_fmu = slave("Leg2Dof", **(leg or {}))
    names, rows = cosim_fmpy.cosimulate(ctrl, leg_fmu, stop, STEP, record=NAMES, jacobi=True)
    ctrl.close()
    leg_fmu.close()
    rows = np.array(rows)
    return {n: rows[:, i] for i, n in enumerate(names)}


def hold_and_exit(r):
    t = r["time"]
    exit_t = first_exit(t, r["beta"])
    before = t < exit_t
    q = np.stack([r["q1"], r["q2"]], axis=1)
    drift = np.linalg.norm(q[before] - q[0], axis=1).max()
    return drift, exit_t


@pytest.mark.parametrize("leg", [{}, {"m1": 9.6, "m2": 9.6}], ids=["paper leg", "heavier leg"])
def test_the_hold_keeps_the_leg_within_a_milliradian_under_jacobi(leg):
    drift, exit_t = hold_and_exit(run(6.0, leg=leg))
    assert drift <= 1e-3, drift
    assert abs(exit_t - 4.435) <= 0.010, exit_t


def test_without_adaptation_the_heavier_leg_falls_under_jacobi():
    # the paper's law (adapt = false): gravity feedforward and damping only in the stop
    r = run(2.0, controller={"adapt": False}, leg={"m1": 9.6, "m2": 9.6})
    q = np.stack([r["q1"], r["q2"]], axis=1)
    assert np.linalg.norm(q - q[0], axis=1).max() > 0.1
