"""RehabSystem.ssp: the closed loop as one SSP 1.0 package, run with fmpy.ssp.simulate_ssp.

What fmpy 0.3.32's SSP support does (fmpy/ssp/simulation.py, ssd.py): it validates
SystemStructure.ssd against the SSP 1.0 schema, instantiates the components and couples them
as the connections say, stepping every component on the connector values of the last
communication point (Jacobi). It ignores the DefaultExperiment (the caller passes stop_time and
step_size; the defaults are 1 s and 1 % of it), the ParameterBindings (only a ParameterSet
passed in is applied), connection transformations, and it starts every connector at 0.0, not
at the FMUs' initial outputs.

What that changes against the contract's Gauss-Seidel run (test_fmpy_cosim.py):
- Jacobi: the leg applies each command one step later (computed from the state at t, it acts
  over [t + h, t + 2h]): two samples of loop delay instead of one. In the initial stop the
  controller's neutralisation of the patient's force lags the force by a step, the leg drifts
  by 0.6 mrad and the exit comes 7 ms earlier (4.429 s); over the run the joint angles differ
  by a few mrad and the mode switches by a few ms. The sampled velocity loop loses margin: per
  sample the speed error follows z^2 - z + g = 0 (g = t_s λ(L)/m) instead of z - 1 + g = 0, so
  it oscillates beyond g = 1/4 instead of 1 and diverges beyond 1 instead of 2; the run's
  λ(L) ≤ 5.8 N.m.s/rad keeps g ≤ 0.05 even on the smallest inertia (m = 0.11 kg.m²).
  Measured here with our own Jacobi master, which starts from the FMUs' initial outputs.
- Zero start (fmpy only): on the first step the controller sees q = (0, 0) and the leg τ = 0.
  q2 = 0 lies outside the joint range (q2_max = -5°), so the supervisor stops at t = 0, and a
  supervisor stop is left only at ‖e‖ ≤ b: the exit moves to ≈ 5.71 s. The rest of the run
  shows the paper's mode sequence.
"""

import zipfile
from xml.etree import ElementTree as ET

import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd

import cosim_fmpy
from conftest import STEP, built, first_exit, segments, slave

OSP = "http://opensimulationplatform.com/SSP/OSPAnnotations"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
}


def switch_times(time, mode):
    return [s[1] for s in segments(time, mode)[1:]]


@pytest.fixture(scope="module")
def ssp_run():
    """fmpy.ssp.simulate_ssp of the whole paper run."""
    return simulate_ssp(str(built("RehabSystem.ssp")), stop_time=280.0, step_size=STEP)


@pytest.fixture(scope="module")
def jacobi_run(rust_paper):
    """Our master, Jacobi, started from the FMUs' initial outputs; every step."""
    ctrl, leg = slave("RehabController"), slave("Leg2Dof")
    record = ["beta", "mode", "q1", "q2"]
    got_names, rows = cosim_fmpy.cosimulate(
        ctrl, leg, 280.0, STEP, record=record, jacobi=True
    )
    ctrl.close()
    leg.close()
    return got_names, np.array(rows)


def test_the_ssd_is_ssp_1_0_and_follows_the_contract():
    path = built("RehabSystem.ssp")
    ssd = read_ssd(
        str(path), validate=True
    )  # against fmpy's copy of the SSP 1.0 schema
    assert ssd.version == "1.0"
    comps = {c.name: c for c in ssd.system.elements}
    assert {n: c.source for n, c in comps.items()} == {
        "RehabController": "resources/RehabController.fmu",
        "Leg2Dof": "resources/Leg2Dof.fmu",
    }
    links = {
        (c.startElement, c.startConnector, c.endElement, c.endConnector)
        for c in ssd.system.connections
    }
    contract = {
        ("Leg2Dof", n, "RehabController", n) for n in cosim_fmpy.LEG_TO_CONTROLLER
    }
    contract |= {
        ("RehabController", n, "Leg2Dof", n) for n in cosim_fmpy.CONTROLLER_TO_LEG
    }
    # the contract and nothing else: every connection joins two components (libcosim refuses
    # one to the system's boundary)
    assert links == contract
    assert ssd.system.connectors == []
    # every input connector is the end of a connection: fmpy 0.3.32 wires one that is not to
    # the source of the input connector before it (resume would read the leg's Fh_y)
    for c in comps.values():
        inputs = {k.name for k in c.connectors if k.kind == "input"}
        assert inputs == {e for (_, _, el, e) in links if el == c.name}, c.name
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
        for name in comps:
            assert z.read(f"resources/{name}.fmu") == built(f"{name}.fmu").read_bytes()
    exp = root.find("ssd:DefaultExperiment", NS)
    assert (float(exp.get("startTime")), float(exp.get("stopTime"))) == (0.0, 280.0)
    annotations = {
        a.get("type"): a[0] for a in exp.findall("ssd:Annotations/ssc:Annotation", NS)
    }
    osp = annotations["com.opensimulationplatform"]
    assert osp.tag == f"{{{OSP}}}Algorithm" and osp.attrib == {}
    assert float(osp.find(f"{{{OSP}}}FixedStepAlgorithm").get("baseStepSize")) == STEP
    coupling = annotations["org.rehab-fmu.coupling"]
    assert (
        coupling.get("algorithm") == "Gauss-Seidel"
        and float(coupling.get("stepSize")) == STEP
    )
    units = {u.get("name") for u in root.findall("ssd:Units/ssc:Unit", NS)}
    assert {"rad", "rad/s", "N", "N.m"} <= units


def test_simulate_ssp_starts_every_connector_at_zero(ssp_run):
    first = ssp_run[0]  # the connector values after the first step
    # the controller read q = (0, 0), outside the joint range: it computed its first command
    # for the last trusted posture instead, q0 (its start values), so |e| = |q_d(0) - q0|
    q0 = np.array([7 * np.pi / 36, -13 * np.pi / 36])
    qd0 = np.array([np.pi / 12, -np.pi / 3])
    assert first["RehabController.e_norm"] == pytest.approx(
        np.linalg.norm(qd0 - q0), abs=1e-12
    )
    # the leg fell freely for that step (tau = 0) instead of resting on the holding torque
    assert first["Leg2Dof.dq1"] < -0.01
    # q2 = 0 is outside the joint range: the supervisor holds a stop from t = 0
    assert first["RehabController.supervisor_stop"]


def test_simulate_ssp_leaves_the_stop_where_the_supervisor_lets_it(ssp_run):
    t = ssp_run["time"]
    exit_t = first_exit(t, ssp_run["RehabController.beta"])
    # a supervisor stop ends at |e| <= b (hysteresis), not at |e| < a
    at_b = t[np.nonzero(ssp_run["RehabController.e_norm"] <= np.pi / 18)[0][0]]
    assert abs(exit_t - at_b) <= 1.5 * STEP, (exit_t, at_b)
    # the hold keeps the leg at the first trusted posture (q0 after one step's fall), where
    # |q_d(t) - q| falls to b at about 5.25 s
    assert 5.2 < exit_t < 5.3, exit_t
    assert not ssp_run["RehabController.supervisor_stop"][t > exit_t].any()


def test_simulate_ssp_shows_the_paper_mode_sequence(ssp_run, rust_paper):
    names, gs, _ = rust_paper
    segs = segments(ssp_run["time"], ssp_run["RehabController.mode"])
    assert [s[0] for s in segs] == [0, 1, 2, 1, 2, 0], segs
    # after the exit the switches come where the Gauss-Seidel run has them (its CSV has a row
    # every 10 ms)
    ours = switch_times(ssp_run["time"], ssp_run["RehabController.mode"])[1:]
    theirs = switch_times(gs[:, 0], gs[:, names.index("mode")])[1:]
    assert np.allclose(ours, theirs, atol=0.02), (ours, theirs)
    # and the leg follows it within a few mrad between the exit transient and the push
    k = np.round(gs[:, 0] / STEP).astype(int)
    window = (gs[:, 0] > 20.0) & (gs[:, 0] < 270.0)
    for j in ("q1", "q2"):
        # simulate_ssp's row at t holds the leg's outputs after its step: the state at t + h
        ssp_q = ssp_run[f"Leg2Dof.{j}"][k - 1][window]
        assert np.abs(ssp_q - gs[window, names.index(j)]).max() < 0.01, j


def test_jacobi_coupling_alone_keeps_the_exit_and_the_modes(jacobi_run, rust_paper):
    names, gs, every = rust_paper
    got_names, jac = jacobi_run
    col = {n: jac[:, i] for i, n in enumerate(got_names)}
    exit_t = first_exit(col["time"], col["beta"])
    # the position hold keeps the leg at q0 although the leg feels each command a step late:
    # the exit is the Gauss-Seidel run's (whose CSV has a row every 10 ms)
    gs_exit = first_exit(gs[:, 0], gs[:, names.index("beta")])
    assert abs(exit_t - 4.435) <= 0.01, exit_t
    assert abs(exit_t - gs_exit) <= every * STEP, (exit_t, gs_exit)  # its CSV: every 10 ms
    sub = {n: v[::every] for n, v in col.items()}
    assert [s[0] for s in segments(sub["time"], sub["mode"])] == [0, 1, 2, 1, 2, 0]
    ours = switch_times(sub["time"], sub["mode"])[1:]
    theirs = switch_times(gs[:, 0], gs[:, names.index("mode")])[1:]
    assert np.allclose(ours, theirs, atol=0.02), (ours, theirs)
    before_push = gs[:, 0] < 270.0
    for j in ("q1", "q2"):
        diff = np.abs(sub[j][before_push] - gs[before_push, names.index(j)]).max()
        assert 1e-6 < diff < 0.01, (j, diff)  # not the same run, but close to it
