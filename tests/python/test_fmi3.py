"""The FMI 3.0 twins (target/fmu/fmi3/) against the FMI 2.0 FMUs, with fmpy 0.3.32:

* fmpy.simulate_fmu of the FMI 3.0 RehabController from the cross-check input CSV (the leg
  held still at q0, F_h = 0) gives the FMI 2.0 run of test_open_loop.py bit for bit on every
  output column the two share;
* the coupled paper run through the FMI 3.0 pair with fmpy's FMU3Slave (the contract's
  Gauss-Seidel loop of examples/cosim_fmpy.py, 1 ms) equals the same run through the FMI 2.0
  pair with FMU2Slave (the `fmpy_paper` run of test_fmpy_cosim.py) bit for bit on every column;
* fmpy's validation finds no problem in either FMI 3.0 FMU;
* fmu-manipulation-toolbox 2.0 builds an FMI 3.0 container (`fmucontainer -fmi 3`, the
  Python side's `make_fmu(..., fmi_version=3)`) of the two FMI 3.0 FMUs, and fmpy runs it: a
  sequential one is the FMI 2.0 sequential container's run bit for bit (over 30 s) and leaves
  the initial safety-stop at 4.436 s, as test_containers.py's do: β first falls below 1 in the
  row at 4.437 s, which holds the controller's outputs of the step from 4.436 s. (The
  container's own log says "[ERROR] Solver configure...." for either version's container: a
  label of the toolbox's, the container answers fmi3OK.)

Exact equality is what to expect: the same Rust code computes every value, fmpy hands the
doubles through ctypes unchanged, and both versions get the same calls in the same order with
the same arguments (FMI 3.0's fmi3EnterInitializationMode takes the start time that FMI 2.0's
fmi2SetupExperiment takes).
"""

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.util import read_csv
from fmpy.validation import validate_fmu

import cosim_fmpy
from conftest import STEP, built, first_exit, segments
from containers import build_container, run_container
from test_open_loop import xc  # noqa: F401  (the cross-check directory fixture)

CONTROLLER, LEG = "RehabController", "Leg2Dof"
# fmpy's FMI 3.0 type names, as the FMI 2.0 ones examples/cosim_fmpy.py reads by
FMI3_TYPES = {"Float64": "Real", "Int32": "Integer", "Boolean": "Boolean", "String": "String"}
COUPLED_STOP = 280.0


def fmi3(name):
    """An FMI 3.0 FMU the main command wrote into target/fmu/fmi3."""
    return built(f"fmi3/{name}.fmu")


class _Fmu3AsFmu2:
    """FMU3Slave behind the few FMU2Slave calls examples/cosim_fmpy.py makes."""

    def __init__(self, fmu):
        self.fmu = fmu
        self.getReal, self.setReal = fmu.getFloat64, fmu.setFloat64
        self.getInteger, self.setInteger = fmu.getInt32, fmu.setInt32
        self.getBoolean, self.setBoolean = fmu.getBoolean, fmu.setBoolean
        self.setString = fmu.setString

    def doStep(self, currentCommunicationPoint, communicationStepSize):
        self.fmu.doStep(currentCommunicationPoint, communicationStepSize)

    def terminate(self):
        self.fmu.terminate()

    def freeInstance(self):
        self.fmu.freeInstance()


class Slave3(cosim_fmpy.Slave):
    """cosim_fmpy.Slave for an FMI 3.0 FMU: instantiated with FMU3Slave, initialized at t = 0
    with the parameters set in between, as the FMI 2.0 Slave is."""

    def __init__(self, path, params=None, names=None):
        self.md = read_model_description(path)
        assert self.md.fmiVersion == "3.0", self.md.fmiVersion
        self.names = names or {}
        self.var = {v.name: v for v in self.md.modelVariables}
        for v in self.var.values():
            v.type = FMI3_TYPES.get(v.type, v.type)
        fmu = FMU3Slave(
            guid=self.md.guid,  # fmpy keeps the instantiationToken here
            unzipDirectory=extract(path),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=self.md.modelName,
        )
        fmu.instantiate()
        self.fmu = _Fmu3AsFmu2(fmu)
        fmu.enterInitializationMode(startTime=0.0)
        for name, value in (params or {}).items():
            self.set(name, value)
        fmu.exitInitializationMode()


def open_loop(path, xc_dir, output):
    """simulate_fmu of one controller FMU from the cross-check input, every step."""
    return simulate_fmu(
        str(path),
        start_time=0.0,
        stop_time=10.0,
        output_interval=STEP,
        input=read_csv(str(xc_dir / "RehabController_in.csv")),
        output=output,
    )


@pytest.fixture(scope="module")
def open_loops(xc):  # noqa: F811
    md2 = read_model_description(str(built(f"{CONTROLLER}.fmu")))
    md3 = read_model_description(str(fmi3(CONTROLLER)))
    outputs3 = {v.name for v in md3.modelVariables if v.causality == "output"}
    shared = [v.name for v in md2.modelVariables if v.causality == "output" and v.name in outputs3]
    return (
        shared,
        open_loop(built(f"{CONTROLLER}.fmu"), xc, shared),
        open_loop(fmi3(CONTROLLER), xc, shared),
    )


def test_the_fmi3_controller_has_every_fmi2_output(open_loops):
    shared, _, _ = open_loops
    md2 = read_model_description(str(built(f"{CONTROLLER}.fmu")))
    assert shared == [v.name for v in md2.modelVariables if v.causality == "output"]
    assert len(shared) >= 10


def test_simulate_fmu_of_the_fmi3_controller_is_the_fmi2_run_bit_for_bit(open_loops):
    shared, run2, run3 = open_loops
    assert len(run3) == len(run2) == 10001
    assert np.array_equal(run3["time"], run2["time"])
    differ = {
        n: float(np.abs(run3[n] - run2[n]).max())
        for n in shared
        if not np.array_equal(run3[n], run2[n])
    }
    assert not differ, differ
    # not trivially equal: the run leaves the stop and the controller works
    assert abs(first_exit(run3["time"], run3["beta"]) - 1e-3 - 4.435) <= 0.01
    assert np.ptp(run3["tau1"]) > 1.0


@pytest.fixture(scope="module")
def fmi3_paper(rust_paper):
    """The paper run of `fmpy_paper` through the FMI 3.0 pair with FMU3Slave."""
    names, rows, every = rust_paper
    stop = rows[-1, 0] + every * STEP
    ctrl, leg = Slave3(str(fmi3(CONTROLLER))), Slave3(str(fmi3(LEG)))
    got_names, got = cosim_fmpy.cosimulate(ctrl, leg, stop, STEP, record=names[1:], every=every)
    ctrl.close()
    leg.close()
    return got_names, np.array(got)


def test_the_coupled_fmi3_pair_is_the_fmi2_pair_bit_for_bit(fmi3_paper, fmpy_paper):
    names3, got3 = fmi3_paper
    names2, got2 = fmpy_paper
    assert names3 == names2
    assert got3.shape == got2.shape
    assert got3[-1, 0] == pytest.approx(COUPLED_STOP - 0.01, abs=0.011)
    differ = {
        n: float(np.abs(got3[:, i] - got2[:, i]).max())
        for i, n in enumerate(names3)
        if not np.array_equal(got3[:, i], got2[:, i])
    }
    assert not differ, differ
    segs = segments(got3[:, 0], got3[:, names3.index("mode")])
    assert [s[0] for s in segs] == [0, 1, 2, 1, 2, 0], segs


@pytest.mark.parametrize("model", [CONTROLLER, LEG])
def test_fmpy_validates_the_fmi3_fmu(model):
    path = fmi3(model)
    assert read_model_description(str(path)).fmiVersion == "3.0"
    assert validate_fmu(str(path)) == []


@pytest.fixture(scope="module")
def fmi3_sequential_container(tmp_path_factory):
    return build_container(
        tmp_path_factory.mktemp("container-fmi3"),
        sequential=True,
        source="fmi3",
        fmi_version=3,
        name="RehabLoopFmi3.fmu",
    )


def test_an_fmi3_container_of_the_fmi3_pair_is_the_fmi2_one(
    fmi3_sequential_container, sequential_container
):
    md = read_model_description(str(fmi3_sequential_container))
    assert md.fmiVersion == "3.0"
    assert validate_fmu(str(fmi3_sequential_container)) == []
    run3 = run_container(fmi3_sequential_container, 30.0)
    run2 = run_container(sequential_container, 30.0)
    # a row holds the outputs of the step that ended there: the exit is the step before it
    assert run3["mode"][0] == 0
    exit_t = first_exit(run3["time"], run3["beta"]) - STEP
    assert exit_t == pytest.approx(4.436, abs=2e-3), exit_t
    assert abs(exit_t - 4.435) <= 0.010, exit_t
    assert len(run3) == len(run2)
    for n in run2.dtype.names:
        assert np.array_equal(run3[n], run2[n]), n
