"""The two packaged FMUs loaded by fmpy's FMU2Slave and coupled as SPEC §2 says (Gauss-Seidel,
1 ms): the controller leaves safety-stop at t = 4.435 s and shows the paper's mode sequence."""
import pathlib

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = ROOT / "target" / "fmu"

PLANT_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_PLANT = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]


class Loaded:
    def __init__(self, name):
        path = FMU_DIR / f"{name}.fmu"
        if not path.is_file():
            pytest.fail(f"{path} is missing: build it with `cargo run --release -p fmu-build`")
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()

    def vrs(self, names):
        return [self.vr[n] for n in names]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def cosimulate(stop, step=1e-3):
    ctrl, leg = Loaded("RehabController"), Loaded("Leg2Dof")
    ctrl.fmu.exitInitializationMode()
    leg.fmu.exitInitializationMode()
    p_out, c_in = leg.vrs(PLANT_TO_CONTROLLER), ctrl.vrs(PLANT_TO_CONTROLLER)
    c_out, p_in = ctrl.vrs(CONTROLLER_TO_PLANT), leg.vrs(CONTROLLER_TO_PLANT)
    probe = ctrl.vrs(["beta"])
    mode_vr = ctrl.vrs(["mode"])
    rows = []
    n = int(round(stop / step))
    for k in range(n):
        t = k * step
        ctrl.fmu.setReal(c_in, leg.fmu.getReal(p_out))
        ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        beta = ctrl.fmu.getReal(probe)[0]
        mode = ctrl.fmu.getInteger(mode_vr)[0]
        rows.append((t, beta, mode))
        leg.fmu.setReal(p_in, ctrl.fmu.getReal(c_out))
        leg.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
    ctrl.close()
    leg.close()
    return rows


@pytest.fixture(scope="module")
def paper_run():
    return cosimulate(280.0)


def test_leaves_safety_stop_at_4_435_s(paper_run):
    assert paper_run[0][2] == 0
    exit_t = next(t for t, beta, _ in paper_run if beta < 1.0)
    assert abs(exit_t - 4.435) <= 0.01, exit_t


def test_shows_the_paper_mode_sequence(paper_run):
    segments = []
    for t, _, mode in paper_run:
        if not segments or segments[-1][0] != mode:
            segments.append([mode, t, t])
        segments[-1][2] = t
    modes = [s[0] for s in segments]
    assert modes == [0, 1, 2, 1, 2, 0], segments
    for mode, start, end in segments[1:5]:
        assert end - start >= 10.0, (mode, start, end)
