"""Success of a run against the built-in patient it ran with (the leg's `scenario` parameter),
judged from its table row alone (the rehab-cosim summary's figures), so a changed rule needs no
new runs.

Every run, whatever its patient:
    the initial safety-stop (the approach to the path) ends, i.e. beta first drops below 1, at
    INITIAL_EXIT_S +- INITIAL_EXIT_TOL (4.435 +- 0.05 s); the runs start at t = 0, so the exit
    time is the summary's `initial_stop_s`; and the leg is never faster than dq_max (the row's
    `controller.dq_max`, else the controller's default 3 rad/s): the summary's `max_abs_dq`, the
    fastest speed reading of either joint, when the table has it.

weak (the patient lags; the robot leads):
    no safety-stop after the initial one (`safety_stop_count` = 0), and the RMS |e| of the last
    cycle (`rms_e_per_cycle[-1]`) <= WEAK_LAST_CYCLE_RMS (0.02 rad).

strong (the patient leads):
    no safety-stop after the initial one, and max |e| < a after it (a: the row's
    `controller.a`, else the controller's default 15 deg). The summary has no max |e| yet; when
    it gives `max_e_after_initial_stop` that is compared with a. Until then the first condition
    implies the second: beta of Eq 8 is 1, the mode safety-stop, exactly when |e| >= a, so a run
    that never re-enters safety-stop has |e| < a at every step after the initial stop.

paper (the paper's scenario: the excessive push from 271 s, the stop held while it lasts):
    the run lasts at least PAPER_PUSH_STOP_S (271 s), it has exactly one safety-stop after the
    initial one, entered at >= 271 s (`first_stop_t`), and it holds while the push lasts: the
    time in safety-stop after the initial stop (`safety_stop_s - initial_stop_s`) reaches from
    the entry to the end of the run, or at least to PAPER_PUSH_FADE_S (279.7 s, where the push
    fades out along its 0.3 s ramp: the controller may release a stop once the patient's force
    has fallen below its release_force), to half a step. A run that leaves the push's stop
    earlier, or enters another, is not a success, whatever mode it ends in.

passive, and a sweep's own generated patients: no rule (success is None).

A run that failed (status "error") is not a success: a leg the controller cannot run counts
against it.
"""

from __future__ import annotations

import json
import math
from typing import Any, NamedTuple

INITIAL_EXIT_S = 4.435
INITIAL_EXIT_TOL = 0.05
WEAK_LAST_CYCLE_RMS = 0.02
PAPER_PUSH_STOP_S = 271.0
PAPER_PUSH_FADE_S = 279.7  # the paper scenario's push (271 s + 9 s) starts to fade out here
DEFAULT_A = math.radians(15.0)  # the controller's default safety-stop threshold
DEFAULT_STEP = 1e-3  # the controller's DefaultExperiment step
DEFAULT_DQ_MAX = 3.0  # the controller's default speed limit [rad/s]
RULES = ("weak", "strong", "paper")  # the patients with a rule, in report order


def _num(v: Any) -> float:
    if v is None or v == "":
        return math.nan
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _last_cycle_rms(row: dict[str, Any]) -> float:
    v = row.get("rms_e_last_cycle")
    if v not in (None, ""):
        return _num(v)
    cycles = row.get("rms_e_per_cycle") or "[]"
    cycles = json.loads(cycles) if isinstance(cycles, str) else cycles
    return float(cycles[-1]) if cycles else math.nan


def patient(row: dict[str, Any]) -> str | None:
    """The built-in scenario of a row, None for a generated patient."""
    v = row.get("leg.scenario")
    return str(v) if v not in (None, "") else None


class Verdict(NamedTuple):
    """`ok`: the run's success, None where no rule applies; `kind`: which condition failed
    first (or "success"), a fixed phrase; `detail`: the figures that decided it."""

    ok: bool | None
    kind: str
    detail: str = ""

    def __str__(self) -> str:
        return f"{self.kind}: {self.detail}" if self.detail else self.kind


def judge(row: dict[str, Any]) -> Verdict:
    """The verdict on one table row (strings as read from the CSV, or numbers)."""
    name = patient(row)
    if name not in RULES:
        return Verdict(None, f"no rule for {'a generated patient' if name is None else name}")
    if row.get("status") != "ok":
        return Verdict(False, "run failed", str(row.get("error") or "no message"))
    exit_s = _num(row.get("initial_stop_s"))
    if not abs(exit_s - INITIAL_EXIT_S) <= INITIAL_EXIT_TOL:
        return Verdict(
            False,
            f"initial stop exit not {INITIAL_EXIT_S} +- {INITIAL_EXIT_TOL} s",
            f"left at {exit_s:.3f} s",
        )
    fastest = row.get("max_abs_dq")
    if fastest not in (None, ""):
        dq_max = _num(row.get("controller.dq_max"))
        dq_max = DEFAULT_DQ_MAX if math.isnan(dq_max) else dq_max
        if not _num(fastest) <= dq_max:
            return Verdict(
                False, "faster than dq_max", f"{_num(fastest):.3f} rad/s, dq_max {dq_max:g} rad/s"
            )
    stops = _num(row.get("safety_stop_count"))
    first = _num(row.get("first_stop_t"))
    if name in ("weak", "strong") and stops != 0:
        return Verdict(
            False, "safety-stop", f"at {first:.3f} s ({stops:.0f} after the initial one)"
        )
    if name == "weak":
        last = _last_cycle_rms(row)
        if not last <= WEAK_LAST_CYCLE_RMS:
            return Verdict(
                False, f"last-cycle RMS |e| > {WEAK_LAST_CYCLE_RMS} rad", f"{last:.4f} rad"
            )
        return Verdict(True, "success", f"no stop, last-cycle RMS |e| {last:.4f} rad")
    if name == "strong":
        a = _num(row.get("controller.a"))
        a = DEFAULT_A if math.isnan(a) else a
        max_e = _num(row.get("max_e_after_initial_stop"))
        if not math.isnan(max_e):
            if not max_e < a:
                return Verdict(False, "max |e| >= a", f"{max_e:.4f} rad, a = {a:.4f} rad")
            return Verdict(True, "success", f"no stop, max |e| {max_e:.4f} rad < a")
        return Verdict(True, "success", "no stop (so |e| < a after the initial stop)")
    # paper
    stop = _num(row.get("stop"))
    if not stop >= PAPER_PUSH_STOP_S:
        return Verdict(False, f"run shorter than {PAPER_PUSH_STOP_S:g} s", f"ends at {stop:g} s")
    if not stops >= 1:
        return Verdict(False, "no safety-stop after the push")
    if not first >= PAPER_PUSH_STOP_S:
        return Verdict(False, f"safety-stop before {PAPER_PUSH_STOP_S:g} s", f"at {first:.3f} s")
    if stops != 1:
        # more than one entry: it left the push's stop (whatever mode it ended in)
        return Verdict(
            False, "left the push's safety-stop", f"{stops:.0f} entries, the first at {first:.3f} s"
        )
    step = _num(row.get("step"))
    step = DEFAULT_STEP if math.isnan(step) else step
    held = _num(row.get("safety_stop_s")) - exit_s
    until = min(stop, PAPER_PUSH_FADE_S)
    if not held >= (until - first) - 0.5 * step:
        return Verdict(
            False, "left the push's safety-stop", f"in it {held:.3f} s of {stop - first:.3f} s"
        )
    return Verdict(True, "success", f"safety-stop at {first:.3f} s, held while the push lasted")


def success(row: dict[str, Any]) -> bool | None:
    """The run's success, None where no rule applies."""
    return judge(row).ok
