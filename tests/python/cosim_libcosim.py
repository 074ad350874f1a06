"""Running the FMUs in OSP libcosim (libcosimpy), the second importer of the tests.

libcosim loads FMUs through FMI Library, keeps time as int64 nanoseconds and steps every
simulator on the values of the last communication point (its fixed-step algorithm is Jacobi).
What it records comes from a time-series observer: one sample per step, stamped with the time
at the step's end (the outputs of the step over [t - h, t] are the sample at t), and one at the
start time with the values after initialization. libcosimpy's reader of these samples cuts as
many samples off the end as it got samples numbered 0, so the initialization's sample would
take the last one with it: the samples here start at step 1.
"""

import numpy as np
from libcosimpy.CosimEnums import CosimVariableType
from libcosimpy.CosimExecution import CosimExecution
from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
from libcosimpy.CosimObserver import CosimObserver
from libcosimpy.CosimSlave import CosimLocalSlave
from libcosimpy._internal import get_last_error_message

# the contract: what the leg sends the controller, and what the controller sends back
LEG_TO_CONTROLLER = ["q1", "q2", "dq1", "dq2", "Fh_x", "Fh_y"]
CONTROLLER_TO_LEG = ["tau1", "tau2", "q_des1", "q_des2", "dq_des1", "dq_des2"]
NS = 1_000_000_000  # libcosim's time unit per second

log_output_level(CosimLogLevel.ERROR)


def ns(seconds):
    """A time in libcosim's integer nanoseconds."""
    return int(round(seconds * NS))


def last_error():
    return get_last_error_message()


class Run:
    """A libcosim execution and the indices and variables of its simulators."""

    def __init__(self, execution):
        self.execution = execution
        self.index = {s.name.decode(): s.index for s in execution.slave_infos()}
        self.variables = {
            name: {v.name.decode(): v for v in execution.slave_variables(i)}
            for name, i in self.index.items()
        }
        self.series = None

    def variable(self, slave, name):
        return self.variables[slave][name]

    def observe(self, watch, steps):
        """Records every step of `watch` ([(slave, variable), ...], Real or Integer)."""
        self.series = CosimObserver.create_time_series(buffer_size=steps + 1)
        self.execution.add_observer(self.series)
        self.watch = list(watch)
        for slave, name in self.watch:
            v = self.variable(slave, name)
            ok = self.series.start_time_series(
                self.index[slave], v.reference, CosimVariableType(v.type)
            )
            assert ok, (slave, name, last_error())

    def samples(self, count):
        """{"time": s, "slave.name": values} of what `observe` recorded: steps 1 to count."""
        out = {}
        for slave, name in self.watch:
            v = self.variable(slave, name)
            get = (
                self.series.time_series_integer_samples
                if CosimVariableType(v.type) == CosimVariableType.INTEGER
                else self.series.time_series_real_samples
            )
            times, steps, values = get(self.index[slave], v.reference, 1, count)
            assert list(steps[:1]) == [1] and len(steps) == count, (slave, name)
            out.setdefault("time", np.asarray(times, dtype=np.int64) / NS)
            out[f"{slave}.{name}"] = np.asarray(values)
        return out


def from_ssp(path, step_size=None):
    """`CosimExecution.from_ssp_file`, the step size (s) passed on when given."""
    kwargs = {} if step_size is None else {"step_size": ns(step_size)}
    return Run(CosimExecution.from_ssp_file(ssp_path=str(path), **kwargs))


def by_contract(controller_fmu, leg_fmu, step_size, names=("RehabController", "Leg2Dof")):
    """The two FMUs added to a fixed-step execution and coupled by the contract's names."""
    ex = CosimExecution.from_step_size(step_size=ns(step_size))
    for fmu, name in zip((controller_fmu, leg_fmu), names):
        ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name=name))
    run = Run(ex)
    c, leg = names
    for src, dst, signals in ((leg, c, LEG_TO_CONTROLLER), (c, leg, CONTROLLER_TO_LEG)):
        for n in signals:
            status = ex.connect_real_variables(
                run.index[src],
                run.variable(src, n).reference,
                run.index[dst],
                run.variable(dst, n).reference,
            )
            assert status == 0, (src, dst, n, last_error())
    return run
