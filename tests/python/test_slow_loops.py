"""The stop at the slow loops users run, through the FMUs (the Rust side's
tests/closed_loop/slow_loops.rs runs the same loops in one process): the paper's leg and a leg
20 % heavier (Leg2Dof `m1`, `m2` = 9.6 kg), the `weak` patient, 30 s each, the controller at its
defaults and told nothing of the loop,

- fmpy's FMU2Slave coupled Jacobi (both FMUs step on the previous point's values, as in
  test_jacobi.py: at t = 0 the leg gets the controller's outputs after initialization) at
  communication steps of 1, 2, 5, 10 and 20 ms;
- OSP libcosim's fixed-step algorithm (Jacobi, through libcosimpy) at the same steps;
- fmpy Gauss-Seidel at 1 ms with Leg2Dof's `delay_steps` = 0, 5, 10, 15 and 20 (ms), and at
  10 and 20 ms.

In each, the initial stop ends (β < 1 first within 0.05 s of 4.435 s), the supervisor never
stops the robot (`supervisor_stop` is never true) and the leg's speed readings (Leg2Dof's
`dq1`, `dq2` outputs: with a sensor delay the true speed that much earlier, so those runs are
longer by the delay and their readings cover the 30 s) never pass dq_max = 3 rad/s; a run
beyond 3·dq_max fails whatever else it shows. Where the controller lowered its gains (its
warning "the loop oscillates ..."), the run may still pass: the test says so in a warning, and
checks that the controller's `loop_delay_used` output rose with it.

The runs go to worker processes, one per core, and the figures of every case are written to
the terminal at the end of the module.
"""

import math
import warnings

import pytest

import slow_loops as sl
from conftest import built

EXIT = 4.435  # Eq 8's exit for the nominal leg at q0
EXIT_TOL = 0.05
DQ_MAX = 3.0  # the controller's default speed limit, rad/s
STEPS = (0.001, 0.002, 0.005, 0.01, 0.02)
LEGS = {"paper leg": (), "heavier leg": (("m1", 9.6), ("m2", 9.6))}


def _cases():
    out = []
    for leg, params in LEGS.items():
        for h in STEPS:
            out.append(sl.Case("fmpy-jacobi", h, 0, leg, params))
        for h in STEPS:
            out.append(sl.Case("libcosim", h, 0, leg, params))
        for delay in (0, 5, 10, 15, 20):
            out.append(sl.Case("fmpy-gauss-seidel", 0.001, delay, leg, params))
        for h in (0.01, 0.02):
            out.append(sl.Case("fmpy-gauss-seidel", h, 0, leg, params))
    return out


CASES = _cases()


def _id(case):
    delay = (
        f"-delay{case.delay_steps * case.step * 1e3:g}ms" if case.delay_steps else ""
    )
    return f"{case.leg.split()[0]}-{case.master}-{case.step * 1e3:g}ms{delay}"


def _figures(r):
    exit_t = r.exit
    lowered = r.gains_lowered
    return (
        f"{r.case}: exit {'never' if exit_t is None else f'{exit_t:.3f} s'}, "
        f"fastest reading {r.fastest:.3f} rad/s, supervisor stop "
        f"{'yes' if r.supervisor_stop.any() else 'no'}, loop_delay_used "
        f"{r.loop_delay_used[0] * 1e3:.1f} -> {r.loop_delay_used[-1] * 1e3:.1f} ms, "
        f"gains lowered {len(lowered)}x, {r.wall_s:.1f} s"
    )


@pytest.fixture(scope="module")
def results(request):
    out = sl.run_all(CASES, built("RehabController.fmu"), built("Leg2Dof.fmu"))
    yield out
    plugins = request.config.pluginmanager
    reporter = plugins.getplugin("terminalreporter")
    capture = plugins.getplugin("capturemanager")
    if reporter is not None and capture is not None:
        with capture.global_and_fixture_disabled():
            reporter.write_line("")
            reporter.write_line("slow loops through the FMUs (test_slow_loops.py):")
            for case in CASES:
                reporter.write_line("  " + _figures(out[case]))
                for line in out[case].gains_lowered:
                    reporter.write_line(f"    {line}")


@pytest.mark.parametrize("case", CASES, ids=_id)
def test_the_stop_holds_and_the_leg_stays_slow(case, results):
    r = results[case]
    print(_figures(r))
    failures = []
    fastest = r.fastest
    if math.isnan(fastest) or fastest > 3 * DQ_MAX:
        failures.append(f"a joint at {fastest:.2f} rad/s, beyond 3 dq_max")
    elif fastest > DQ_MAX:
        failures.append(f"a joint at {fastest:.3f} rad/s, beyond dq_max")
    exit_t = r.exit
    if exit_t is None:
        failures.append("the initial stop never ended")
    elif abs(exit_t - EXIT) > EXIT_TOL:
        failures.append(f"the initial stop ended at {exit_t:.3f} s")
    if r.supervisor_stop.any():
        first = r.time[r.supervisor_stop.argmax()]
        failures.append(
            f"the supervisor stopped the robot at {first:.3f} s, "
            f"{int(r.supervisor_stop.sum())} samples; the controller warned: {r.warnings[:4]}"
        )
    lowered = r.gains_lowered
    if lowered:
        warnings.warn(
            f"{case}: the controller lowered its gains: {lowered}", stacklevel=1
        )
    # the controller's own account of it: loop_delay_used rises exactly when it says so
    rises = r.delay_rose
    if len(rises) != len(lowered):
        failures.append(
            f"gains lowered {len(lowered)}x, but loop_delay_used rose at {rises}"
        )
    assert not failures, f"{case}: " + "; ".join(failures)
