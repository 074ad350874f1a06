"""FMU-state calls of the packaged controller timed through fmpy, as a Python master makes them.

    python3 -m venv .venv && .venv/bin/pip install fmpy==0.3.32
    cargo run --release -p fmu-build -- --no-cosim
    .venv/bin/python benches/fmu_state_fmpy.py [--seconds 12] [--repeat 300] [--fmus target/fmu]

Both archives of target/fmu/ (FMI 2.0) and target/fmu/fmi3/ (FMI 3.0), or of another --fmus
folder: the controller and the
leg are coupled Gauss-Seidel at 1 ms for --seconds of the paper run (by default into the second
task cycle, with the learning buffers filled by the first), then, on that state, --repeat times
each of:

- get + set + free: GetFMUstate into a new state, SetFMUstate of it, FreeFMUstate;
- get, set, free alone (set and free on states taken before the timing);
- get into the same state again (the standard lets the FMU reuse it);
- serialize: SerializedFMUstateSize + SerializeFMUstate into a new buffer (fmpy's
  serializeFMUstate), of one state again and again; get + serialize + free: of a new state
  each time; deserialize: DeSerializeFMUstate into a new state (freed untimed).

Each figure is the median over the repeats with the 25-75 % quartiles, in milliseconds, from
time.perf_counter around fmpy's call: the cost of the ctypes call is in it, as it is for a
Python master.
"""

import argparse
import statistics
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.fmi3 import FMU3Slave

ROOT = Path(__file__).resolve().parent.parent
H = 1e-3
LEG_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_LEG = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]


def load(path, version, name):
    md = read_model_description(str(path))
    unzipped = extract(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    kwargs = dict(
        guid=md.guid,
        unzipDirectory=unzipped,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName=name,
    )
    if version == 2:
        fmu = FMU2Slave(**kwargs)
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        fmu.get, fmu.set = fmu.getReal, fmu.setReal
    else:
        fmu = FMU3Slave(**kwargs)
        fmu.instantiate()
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
        fmu.get, fmu.set = fmu.getFloat64, fmu.setFloat64
    return fmu, vr


def quartiles(samples):
    q = statistics.quantiles(samples, n=4)
    return statistics.median(samples), q[0], q[2]


def timed(repeat, setup, call, teardown=lambda x: None):
    out = []
    for _ in range(repeat):
        arg = setup()
        start = time.perf_counter()
        result = call(arg)
        out.append((time.perf_counter() - start) * 1e3)
        teardown(result)
    return quartiles(out)


def run(version, seconds, repeat, fmus):
    folder = fmus / ("" if version == 2 else "fmi3")
    ctrl, cvr = load(folder / "RehabController.fmu", version, "controller")
    leg, lvr = load(folder / "Leg2Dof.fmu", version, "leg")
    leg_out = [lvr[n] for n in LEG_TO_CONTROLLER]
    ctrl_in = [cvr[n] for n in LEG_TO_CONTROLLER]
    ctrl_out = [cvr[n] for n in CONTROLLER_TO_LEG]
    leg_in = [lvr[n] for n in CONTROLLER_TO_LEG]
    for k in range(round(seconds / H)):
        t = k * H
        ctrl.set(ctrl_in, leg.get(leg_out))
        ctrl.doStep(t, H)
        leg.set(leg_in, ctrl.get(ctrl_out))
        leg.doStep(t, H)

    c = ctrl
    size = len(c.serializeFMUState(c.getFMUState()) if version == 3 else c.serializeFMUstate(c.getFMUstate()))
    if version == 2:
        get, set_, free = c.getFMUstate, c.setFMUstate, c.freeFMUstate
        serialize, deserialize = c.serializeFMUstate, c.deSerializeFMUstate
    else:
        get, set_, free = c.getFMUState, c.setFMUState, c.freeFMUState
        serialize, deserialize = c.serializeFMUState, c.deserializeFMUState
    none = lambda: None

    def get_set_free(_):
        s = get()
        set_(s)
        free(s)

    held = get()
    bytes_ = serialize(held)
    rows = [
        ("get + set + free", timed(repeat, none, get_set_free)),
        ("get", timed(repeat, none, lambda _: get(), free)),
        ("set", timed(repeat, none, lambda _: set_(held))),
        ("free", timed(repeat, get, free)),
    ]
    if version == 2:
        # fmi2GetFMUstate into the state it handed out before
        def again(_):
            c.fmi2GetFMUstate(c.component, c._fmu_state_ref)

        from ctypes import byref

        c._fmu_state_ref = byref(held)
        rows.append(("get into the same state", timed(repeat, none, again)))
    def get_serialize_free(_):
        s = get()
        serialize(s)
        free(s)

    rows += [
        ("serialize", timed(repeat, none, lambda _: serialize(held))),
        ("get + serialize + free", timed(repeat, none, get_serialize_free)),
        ("deserialize", timed(repeat, none, lambda _: deserialize(bytes_), free)),
    ]
    free(held)
    print(f"FMI {version}.0, controller state of {size} bytes at t = {seconds} s, {repeat} repeats")
    for name, (med, q1, q3) in rows:
        print(f"  {name:<24} {med:8.3f} ms   (p25-p75 {q1:.3f}-{q3:.3f})")
    ctrl.terminate()
    ctrl.freeInstance()
    leg.terminate()
    leg.freeInstance()


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=12.0)
    parser.add_argument("--repeat", type=int, default=300)
    parser.add_argument("--fmus", type=Path, default=ROOT / "target" / "fmu")
    args = parser.parse_args()
    for version in (2, 3):
        run(version, args.seconds, args.repeat, args.fmus)


if __name__ == "__main__":
    main()
