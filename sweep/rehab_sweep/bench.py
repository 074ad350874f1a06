"""How fast a sweep goes: the same runs three ways.

1. the Dask sweep (a LocalCluster of `workers` processes), start-up included and not,
2. rehab-cosim serially, one process after the other,
3. fmpy's Python Gauss-Seidel loop over FMU2Slave (as tests/python/test_fmpy_cosim.py couples
   the FMUs), for a few of the runs: it is much slower. Its summaries are compared with
   rehab-cosim's for the same runs, so the benchmark also checks that both agree.
"""

from __future__ import annotations

import json
import math
import tempfile
import time
from pathlib import Path
from typing import Any

from . import runner, spec, task

PLANT_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_PLANT = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]


def bench_sweep(runs: int, stop: float, seed: int = 1) -> spec.Sweep:
    """A population of `runs` weak-to-able patients under the default controller."""
    text = f"""
name = "bench"
seed = {seed}
stop = {stop!r}
[scenario]
period = 10.0
[population]
size = {runs}
k_h = 20.0
d_h = 5.0
f_par = {{ dist = "uniform", low = -3.0, high = 1.5 }}
f_ort = {{ dist = "uniform", low = 0.0, high = 1.0 }}
"""
    return spec.parse(text, "bench")


def serial(runs: list[spec.Run], tools: task.Tools) -> tuple[float, list[dict[str, Any]]]:
    """rehab-cosim once per run, one after the other; (seconds, rows)."""
    t0 = time.perf_counter()
    rows = [task.run_one(r, tools) for r in runs]
    return time.perf_counter() - t0, rows


class _Slave:
    def __init__(self, path: str, name: str):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(path)
        self.dir = extract(path)
        self.var = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate()

    def vrs(self, names: list[str]) -> list[int]:
        return [self.var[n].valueReference for n in names]

    def set(self, name: str, value: Any) -> None:
        v = self.var[name]
        vr = [v.valueReference]
        if v.type == "Real":
            self.fmu.setReal(vr, [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger(vr, [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
        else:
            self.fmu.setString(vr, [str(value)])

    def close(self) -> None:
        import shutil

        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def fmpy_run(run: spec.Run, controller: str, leg: str) -> dict[str, Any]:
    """One run through fmpy, summarised as rehab-cosim summarises it (the fields compared)."""
    ctrl, plant = _Slave(controller, "controller"), _Slave(leg, "leg")
    with tempfile.TemporaryDirectory() as tmp:
        for name, v in run.controller.items():
            ctrl.set(name, v)
        for name, v in run.leg.items():
            plant.set(name, v)
        if "scenario" in plant.var and "scenario" not in run.leg:
            # The run's patient; a leg without a scenario parameter brings its own.
            scenario_file = Path(tmp) / f"patient-{run.key}.toml"
            scenario_file.write_text(spec.scenario_toml(run))
            plant.set("scenario", str(scenario_file))
        # fmpy keeps the DefaultExperiment's attributes as text.
        step = float(run.step or ctrl.md.defaultExperiment.stepSize or 1e-3)
        for s in (ctrl, plant):
            s.fmu.setupExperiment(startTime=0.0, stopTime=run.stop)
            s.fmu.enterInitializationMode()
        for s in (ctrl, plant):
            s.fmu.exitInitializationMode()
        p_out, c_in = plant.vrs(PLANT_TO_CONTROLLER), ctrl.vrs(PLANT_TO_CONTROLLER)
        c_out, p_in = ctrl.vrs(CONTROLLER_TO_PLANT), plant.vrs(CONTROLLER_TO_PLANT)
        real_vr = ctrl.vrs(["tau1", "tau2", "e_norm"])
        int_vr = ctrl.vrs(["mode", "cycle"])
        n = 0
        k = 0
        mode_n = [0, 0, 0, 0]
        stop_entries = 0
        last_mode = None
        cycles: list[list[float]] = []  # [cycle value, sum e^2, samples]
        peak = 0.0
        # The same end condition as the Rust master: t < stop - h/2.
        while k * step < run.stop - 0.5 * step:
            t = k * step
            ctrl.fmu.setReal(c_in, plant.fmu.getReal(p_out))
            ctrl.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            tau1, tau2, e = ctrl.fmu.getReal(real_vr)
            mode, cycle = ctrl.fmu.getInteger(int_vr)
            plant.fmu.setReal(p_in, ctrl.fmu.getReal(c_out))
            plant.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
            mode_n[mode if mode in (0, 1, 2) else 3] += 1
            if last_mode is not None and mode != last_mode and mode == 0:
                stop_entries += 1
            last_mode = mode
            if not cycles or cycles[-1][0] != cycle:
                cycles.append([cycle, 0.0, 0])
            cycles[-1][1] += e * e
            cycles[-1][2] += 1
            peak = max(peak, math.hypot(tau1, tau2))
            n += 1
            k += 1
    ctrl.close()
    plant.close()
    return {
        "steps": n,
        "safety_stop_count": stop_entries,
        "share_safety_stop": mode_n[0] / n,
        "share_robot_dominant": mode_n[1] / n,
        "share_patient_dominant": mode_n[2] / n,
        "rms_e_per_cycle": [math.sqrt(c[1] / c[2]) for c in cycles],
        "peak_tau": peak,
    }


def agree(fmpy_summary: dict[str, Any], row: dict[str, Any], rel: float = 1e-9) -> list[str]:
    """Where an fmpy summary and a rehab-cosim row of the same run differ (empty: nowhere)."""
    diffs = []

    def close(a: float, b: float) -> bool:
        return abs(a - b) <= rel * max(abs(a), abs(b), 1.0)

    for k in ("steps", "safety_stop_count"):
        if int(fmpy_summary[k]) != int(float(row[k])):
            diffs.append(f"{k}: fmpy {fmpy_summary[k]}, rehab-cosim {row[k]}")
    for k in ("share_safety_stop", "share_robot_dominant", "share_patient_dominant", "peak_tau"):
        if not close(fmpy_summary[k], float(row[k])):
            diffs.append(f"{k}: fmpy {fmpy_summary[k]}, rehab-cosim {row[k]}")
    a = fmpy_summary["rms_e_per_cycle"]
    b = (
        json.loads(row["rms_e_per_cycle"])
        if isinstance(row["rms_e_per_cycle"], str)
        else row["rms_e_per_cycle"]
    )
    if len(a) != len(b) or not all(close(x, y) for x, y in zip(a, b, strict=True)):
        diffs.append(f"rms_e_per_cycle: fmpy {a}, rehab-cosim {b}")
    return diffs


def run(
    runs: int = 48,
    stop: float = 30.0,
    workers: int = 2,
    fmpy_runs: int = 3,
    cosim: str | None = None,
    controller: str | None = None,
    leg: str | None = None,
    log=print,
) -> dict[str, Any]:
    """Measure; returns the figures (runs/s) and the fmpy cross-check."""
    sweep = bench_sweep(runs, stop)
    paths = (
        runner.find_cosim(cosim),
        runner.find_fmu("RehabController", controller),
        runner.find_fmu("Leg2Dof", leg),
    )
    cosim, controller, leg = (task.Artifact(Path(p).name, p) for p in paths)
    tools = task.Tools({task.platform_tuple(): cosim}, controller, leg)
    result: dict[str, Any] = {"runs": runs, "stop_s": stop, "workers": workers}

    log(f"bench: {runs} runs of {stop} s simulated")
    # 1. rehab-cosim serially.
    serial_s, serial_rows = serial(sweep.runs, tools)
    bad = [r for r in serial_rows if r["status"] != "ok"]
    if bad:
        raise RuntimeError(f"serial run failed: {bad[0]['error']}")
    result["serial_runs_per_s"] = runs / serial_s
    log(f"  rehab-cosim serially:        {runs / serial_s:8.2f} runs/s ({serial_s:.2f} s)")

    # 2. the Dask sweep, cluster start-up included, and without it.
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        client, cluster = runner.make_client(workers=workers)
        t1 = time.perf_counter()
        try:
            out = runner.run_sweep(
                sweep,
                Path(tmp) / "runs.csv",
                cosim=paths[0],
                controller=paths[1],
                leg=paths[2],
                client=client,
                progress=False,
                log=lambda m: None,
            )
            t2 = time.perf_counter()
        finally:
            client.close()
            cluster.close()
        if out.failed or not out.complete:
            raise RuntimeError("the benchmark sweep did not finish cleanly")
        same = all(
            out.rows[r["key"]]["rms_e_per_cycle"] == r["rms_e_per_cycle"] for r in serial_rows
        )
    result["dask_runs_per_s"] = runs / (t2 - t1)
    result["dask_runs_per_s_with_startup"] = runs / (t2 - t0)
    result["dask_startup_s"] = t1 - t0
    result["dask_equals_serial"] = same
    log(
        f"  Dask sweep, {workers} workers:       {runs / (t2 - t1):8.2f} runs/s ({t2 - t1:.2f} s; "
        f"{runs / (t2 - t0):.2f} runs/s with the cluster's {t1 - t0:.1f} s start-up)"
    )

    # 3. fmpy's Python loop, a few runs.
    if fmpy_runs > 0:
        sample = sweep.runs[:fmpy_runs]
        t0 = time.perf_counter()
        summaries = [fmpy_run(r, paths[1], paths[2]) for r in sample]
        fmpy_s = time.perf_counter() - t0
        diffs = {}
        for r, s in zip(sample, summaries, strict=True):
            d = agree(s, next(x for x in serial_rows if x["key"] == r.key))
            if d:
                diffs[r.key] = d
        result["fmpy_runs"] = fmpy_runs
        result["fmpy_runs_per_s"] = fmpy_runs / fmpy_s
        result["fmpy_differences"] = diffs
        log(
            f"  fmpy FMU2Slave loop:         {fmpy_runs / fmpy_s:8.2f} runs/s ({fmpy_runs} runs, "
            f"{fmpy_s:.2f} s); summaries {'agree' if not diffs else 'DIFFER'} with rehab-cosim's"
        )
        result["dask_vs_fmpy"] = result["dask_runs_per_s"] / result["fmpy_runs_per_s"]
    result["dask_vs_serial"] = result["dask_runs_per_s"] / result["serial_runs_per_s"]
    return result
