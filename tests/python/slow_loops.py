"""Runs of the two FMUs at slow loops, for test_slow_loops.py: fmpy's FMU2Slave coupled
Gauss-Seidel or Jacobi (as examples/cosim_fmpy.py couples them, with the controller's warnings
recorded), and OSP libcosim's fixed-step (Jacobi) algorithm (cosim_libcosim.py). Each run
returns what the checks need, as plain data, so that runs can go to worker processes.

Every sample is stamped with the communication point t at which the controller computed the
command it holds: the leg's outputs at t (fmpy), the controller's outputs after its step over
[t, t+h]. The speeds are the leg's outputs dq1, dq2: its readings, which with a sensor delay
of n steps are the true speed n steps earlier; a run with a delay is longer by the delay, so
that its readings cover the true speed over the whole of the run asked for.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import shutil
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field

import numpy as np

LEG_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_LEG = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]
# the controller's warning that its monitor saw the loop oscillate and lowered its gains
GAINS_LOWERED = "the loop oscillates"
# how long the start of a run watches for the leg's first answer (loop_gains.rs,
# ONSET_WINDOW): after it, only the oscillation monitor raises loop_delay_used
ONSET_WINDOW = 0.1


@dataclass(frozen=True)
class Case:
    """One run: which master, the communication step, the leg's sensor delay in steps."""

    master: str  # "fmpy-gauss-seidel", "fmpy-jacobi" or "libcosim"
    step: float
    delay_steps: int
    leg: str  # a name for the leg
    leg_params: tuple = ()  # (name, value) Leg2Dof parameters
    scenario: str = "weak"
    stop: float = 30.0

    def __str__(self) -> str:
        delay = (
            f", sensor delay {self.delay_steps * self.step * 1e3:g} ms"
            if self.delay_steps
            else ""
        )
        return f"{self.leg}, {self.master} {self.step * 1e3:g} ms{delay}"


@dataclass
class Result:
    case: Case
    time: np.ndarray  # the samples' communication points, s
    beta: np.ndarray
    supervisor_stop: np.ndarray  # bool
    dq: np.ndarray  # (n, 2): the leg's speed readings, rad/s
    loop_delay_used: np.ndarray  # s
    warnings: list[str] = field(default_factory=list)  # the controller's warning lines
    wall_s: float = 0.0

    @property
    def exit(self) -> float | None:
        """The first time β < 1 (the initial stop ends), None if it never does."""
        below = np.nonzero(self.beta < 1.0)[0]
        return float(self.time[below[0]]) if below.size else None

    @property
    def fastest(self) -> float:
        """The largest |dq1|, |dq2| of the run (NaN if a reading was not finite)."""
        if not np.all(np.isfinite(self.dq)):
            return float("nan")
        return float(np.abs(self.dq).max())

    @property
    def gains_lowered(self) -> list[str]:
        return [w for w in self.warnings if GAINS_LOWERED in w]

    @property
    def delay_rose(self) -> list[tuple[float, float]]:
        """(t, loop_delay_used) wherever the loop delay the gains respect rose after the start's
        watch for the leg's first answer: only the oscillation monitor raises it then."""
        late = self.time > ONSET_WINDOW
        # (libcosim's steps are whole nanoseconds: 1.5 h wanders in its last digits)
        rises = np.nonzero(late[1:] & (np.diff(self.loop_delay_used) > 1e-9))[0] + 1
        return [(float(self.time[i]), float(self.loop_delay_used[i])) for i in rises]


def _stop(case: Case) -> float:
    return case.stop + case.delay_steps * case.step


_LOG: list[
    tuple[str, str]
] = []  # (instance name, message) the FMUs of this process logged
_CALLBACKS = None


def _callbacks():
    """The process's one set of fmpy callbacks: fmpy's proxy that formats the FMU's "%s"
    keeps one logger per process, so every instance logs to the same function."""
    global _CALLBACKS
    if _CALLBACKS is None:
        from fmpy.fmi2 import (
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )
        from fmpy.logging import addLoggerProxy

        def logger(env, name, status, category, message):
            _LOG.append(
                (name.decode(errors="replace"), message.decode(errors="replace"))
            )

        libc = ctypes.CDLL(None)
        libc.calloc.restype = ctypes.c_void_p
        libc.free.argtypes = [ctypes.c_void_p]
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(logger)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
        addLoggerProxy(ctypes.byref(cb))
        _CALLBACKS = (cb, logger, libc)  # kept alive with the process
    return _CALLBACKS[0]


class _Slave:
    """An fmpy FMU2Slave whose warnings reach `_LOG` under its model's name."""

    def __init__(self, path, params):
        from fmpy import extract, read_model_description
        from fmpy.fmi2 import FMU2Slave

        self.md = read_model_description(path)
        self.var = {v.name: v for v in self.md.modelVariables}
        self.dir = extract(path)
        self.fmu = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=self.dir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=self.md.modelName,
        )
        cb = _callbacks()
        self.fmu.instantiate(callbacks=cb, loggingOn=False)
        self.fmu.setDebugLogging(True, ["logStatusWarning"])
        self.fmu.setupExperiment(startTime=0.0)
        for name, value in params:
            v = self.var[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type == "Integer":
                self.fmu.setInteger([v.valueReference], [int(value)])
            else:
                self.fmu.setString([v.valueReference], [str(value)])
        self.fmu.enterInitializationMode()
        self.fmu.exitInitializationMode()

    def vrs(self, names):
        return (ctypes.c_uint * len(names))(
            *[self.var[n].valueReference for n in names]
        )

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run_fmpy(case: Case, controller: str, leg: str) -> Result:
    """The loop of examples/cosim_fmpy.py (`cosimulate`, with `jacobi`), with the values
    passed in arrays made once: at each point t read the leg's outputs, set them on the
    controller, step it over [t, t+h]; the leg then steps on the command just computed
    (Gauss-Seidel) or on the controller's outputs read before its step (Jacobi: at t = 0 those
    of initialization)."""
    jacobi = case.master == "fmpy-jacobi"
    wall = time.perf_counter()
    _LOG.clear()
    c = _Slave(controller, ())
    leg_params = (
        *case.leg_params,
        ("scenario", case.scenario),
        ("delay_steps", case.delay_steps),
    )
    lg = _Slave(leg, leg_params)
    leg_out, ctrl_in = lg.vrs(LEG_TO_CONTROLLER), c.vrs(LEG_TO_CONTROLLER)
    ctrl_out, leg_in = c.vrs(CONTROLLER_TO_LEG), lg.vrs(CONTROLLER_TO_LEG)
    watch, sup_vr = c.vrs(["beta", "loop_delay_used"]), c.vrs(["supervisor_stop"])
    y = (ctypes.c_double * 6)()
    u = (ctypes.c_double * 6)()
    w = (ctypes.c_double * 2)()
    s = (ctypes.c_int * 1)()
    cf, lf = c.fmu, lg.fmu
    cc, lc = cf.component, lf.component
    n = int(round(_stop(case) / case.step))
    out = np.empty((n, 6))
    h = case.step
    for k in range(n):
        t = k * h
        if jacobi:
            cf.fmi2GetReal(cc, ctrl_out, 6, u)
        lf.fmi2GetReal(lc, leg_out, 6, y)
        cf.fmi2SetReal(cc, ctrl_in, 6, y)
        cf.fmi2DoStep(cc, t, h, 1)
        cf.fmi2GetReal(cc, watch, 2, w)
        cf.fmi2GetBoolean(cc, sup_vr, 1, s)
        out[k] = (t, w[0], s[0], y[2], y[3], w[1])
        if not jacobi:
            cf.fmi2GetReal(cc, ctrl_out, 6, u)
        lf.fmi2SetReal(lc, leg_in, 6, u)
        lf.fmi2DoStep(lc, t, h, 1)
    c.close()
    lg.close()
    warnings = [m for who, m in _LOG if who == c.md.modelName]
    return Result(
        case,
        out[:, 0],
        out[:, 1],
        out[:, 2] != 0,
        out[:, 3:5],
        out[:, 5],
        warnings,
        time.perf_counter() - wall,
    )


class _Stdout:
    """What the process writes to its standard output (file descriptor 1) meanwhile: where
    libcosim's log goes."""

    def __enter__(self):
        self.file = tempfile.TemporaryFile(mode="w+b")
        sys.stdout.flush()
        self.saved = os.dup(1)
        os.dup2(self.file.fileno(), 1)
        return self

    def __exit__(self, *exc):
        ctypes.CDLL(None).fflush(None)
        os.dup2(self.saved, 1)
        os.close(self.saved)
        self.file.seek(0)
        self.text = self.file.read().decode(errors="replace")
        self.file.close()


def _libcosim_warnings(log: str) -> list[str]:
    """The FMUs' warning lines in libcosim's log: `[...] [warning] [FMI status=warning,
    category=logStatusWarning] message`."""
    tag = "category=logStatusWarning] "
    return [line.split(tag, 1)[1] for line in log.splitlines() if tag in line]


def run_libcosim(case: Case, controller: str, leg: str) -> Result:
    """libcosim's fixed-step algorithm (Jacobi; before the first step its initialization
    applies the connections), stepped one communication step at a time so that a last-value
    observer can read every step (its time series has no Boolean samples). Its log, at the
    warning level, gives the controller's warnings."""
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level

    import cosim_libcosim  # noqa: F401  (its import sets the level to errors only)

    log_output_level(CosimLogLevel.WARNING)
    try:
        with _Stdout() as captured:
            result = _run_libcosim(case, controller, leg)
    finally:
        log_output_level(CosimLogLevel.ERROR)
    result.warnings = _libcosim_warnings(captured.text)
    return result


def _run_libcosim(case: Case, controller: str, leg: str) -> Result:
    from libcosimpy.CosimObserver import CosimObserver

    import cosim_libcosim as lc

    wall = time.perf_counter()
    run = lc.by_contract(controller, leg, case.step)
    ex = run.execution
    li, ci = run.index["Leg2Dof"], run.index["RehabController"]
    for name, value in case.leg_params:
        assert ex.real_initial_value(
            li, run.variable("Leg2Dof", name).reference, float(value)
        )
    assert ex.integer_initial_value(
        li, run.variable("Leg2Dof", "delay_steps").reference, case.delay_steps
    )
    assert ex.string_initial_value(
        li, run.variable("Leg2Dof", "scenario").reference, case.scenario
    )
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)

    def ref(slave, names):
        return [run.variable(slave, n).reference for n in names]

    watch = ref("RehabController", ["beta", "loop_delay_used"])
    sup = ref("RehabController", ["supervisor_stop"])
    dq = ref("Leg2Dof", ["dq1", "dq2"])
    n = int(round(_stop(case) / case.step))
    out = np.empty((n, 6))
    for k in range(n):
        assert ex.step(1), lc.last_error()
        b, d = obs.last_real_values(ci, watch)
        (s,) = obs.last_boolean_values(ci, sup)
        v = obs.last_real_values(li, dq)
        # after step k+1: the controller's outputs of its step from t = k h, the leg's speed
        # readings at (k + 1) h
        out[k] = (k * case.step, b, s, v[0], v[1], d)
    return Result(
        case,
        out[:, 0],
        out[:, 1],
        out[:, 2] != 0,
        out[:, 3:5],
        out[:, 5],
        [],
        time.perf_counter() - wall,
    )


def run(case: Case, controller: str, leg: str) -> Result:
    if case.master == "libcosim":
        return run_libcosim(case, controller, leg)
    return run_fmpy(case, controller, leg)


def _run(args):
    return run(*args)


def cost(case: Case) -> float:
    """About how long a run takes, in steps (for the order of the work)."""
    return _stop(case) / case.step


def run_all(cases: list[Case], controller: str, leg: str, processes: int | None = None):
    """Every case, the costliest first, in `processes` worker processes (default: one
    per core); returns {case: Result}."""
    processes = processes or os.cpu_count() or 1
    order = sorted(cases, key=cost, reverse=True)
    # spawned, not forked: the test process may hold libcosim's threads by now
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=processes, mp_context=spawn) as pool:
        results = pool.map(_run, [(c, str(controller), str(leg)) for c in order])
        return dict(zip(order, results, strict=True))
