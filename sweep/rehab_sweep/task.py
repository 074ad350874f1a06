"""What runs on a worker: one `rehab-cosim` process per run, its JSON summary flattened into a
table row. Nothing here raises for a failed run: the row carries the error instead, so one bad
run never loses the sweep.

The rehab-cosim binary and the two FMUs reach a worker one of two ways:
- by path (a LocalCluster, or a cluster whose workers share the file system), or
- shipped: their bytes are scattered to every worker once and written to a per-worker cache
  named by their hash (a cluster without a shared file system).

The FMUs carry a binary for every platform, so any worker loads them; rehab-cosim is a program
for one platform, so a sweep has one per platform its workers run on (the build's own, and
others cross-built, `--cosim-for`), and each worker takes the one for its own platform.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import platform
import socket
import sys
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .spec import PATIENT_FIELDS, Run, scenario_toml

# Summary fields copied to the row as they are (see rehab-cosim's summary).
SCALAR_FIELDS = (
    "safety_stop_count",
    "first_stop_t",
    "safety_stop_s",
    "initial_stop_s",
    "mode_switches",
    "cycles",
    "rms_e",
    "peak_tau",
    "peak_tau_t",
    "supervisor_stop_count",
    "supervisor_stop_s",
    "supervisor_events_total",
    "steps",
)
# Summary fields the success rules use when rehab-cosim gives them (see rehab_sweep.success);
# copied as they are, empty cells while the summary lacks them.
OPTIONAL_FIELDS = (
    "max_e_after_initial_stop",  # max |e| [rad] after the initial stop
    "max_abs_dq",  # the fastest speed reading of either joint [rad/s]
    "coupling",  # how rehab-cosim coupled the two FMUs
)
SHARE_FIELDS = ("safety_stop", "robot_dominant", "patient_dominant", "other")

# The columns of every row, in table order; parameter columns (`controller.NAME`,
# `leg.NAME`, then `loop.NAME`) go between the patient's and the results.
HEAD_COLUMNS = ("key", "index", "patient_id", "leg_id", *PATIENT_FIELDS)
RESULT_COLUMNS = (
    "stop",
    "step",
    "status",
    "error",
    "stopped",
    *SCALAR_FIELDS,
    *OPTIONAL_FIELDS,
    *(f"share_{m}" for m in SHARE_FIELDS),
    "rms_e_last_cycle",
    "rms_e_per_cycle",
    "supervisor_events",
    "wall_s",
    "worker",
)


def columns(
    controller_names: list[str], leg_names: list[str], loop_names: list[str] = ()
) -> list[str]:
    return [
        *HEAD_COLUMNS,
        *(f"controller.{n}" for n in controller_names),
        *(f"leg.{n}" for n in leg_names),
        *(f"loop.{n}" for n in loop_names),
        *RESULT_COLUMNS,
    ]


@dataclass(frozen=True)
class Artifact:
    """A file a run needs: where it is here, and (when shipped) its bytes and hash."""

    name: str
    path: str
    data: bytes | None = None
    sha256: str = ""

    @staticmethod
    def ship(path: str | Path) -> Artifact:
        data = Path(path).read_bytes()
        return Artifact(Path(path).name, str(path), data, hashlib.sha256(data).hexdigest())


@dataclass(frozen=True)
class Tools:
    # rehab-cosim for each platform, by its FMI 3.0 platform tuple (`platform_tuple`)
    cosim: dict[str, Artifact]
    controller: Artifact
    leg: Artifact


_ARCH = {"x86_64": "x86_64", "amd64": "x86_64", "aarch64": "aarch64", "arm64": "aarch64",
         "i386": "x86", "i686": "x86", "x86": "x86"}
_SYSTEM = {"linux": "linux", "win32": "windows", "darwin": "darwin"}


def platform_tuple(machine: str | None = None, system: str | None = None) -> str:
    """This machine's FMI 3.0 platform tuple (`x86_64-linux`, `aarch64-darwin`, ...), the names
    the FMUs' binaries folders use; `machine` and `system` as `platform.machine()` and
    `sys.platform` name them."""
    machine = (machine or platform.machine()).lower()
    system = system or sys.platform
    arch = _ARCH.get(machine, machine)
    return f"{arch}-{_SYSTEM.get(system, system)}"


_materialized: dict[str, str] = {}


def _local_path(a: Artifact) -> str:
    """A path to `a` on this machine: its own, or a cached copy of the shipped bytes."""
    if a.data is None:
        return a.path
    if a.sha256 in _materialized and os.path.exists(_materialized[a.sha256]):
        return _materialized[a.sha256]
    cache = Path(tempfile.gettempdir()) / "rehab-sweep-cache" / a.sha256
    target = cache / a.name
    if not target.exists():
        cache.mkdir(parents=True, exist_ok=True)
        # Write beside, then rename: two workers on one machine never see half a file.
        fd, tmp = tempfile.mkstemp(dir=cache)
        with os.fdopen(fd, "wb") as f:
            f.write(a.data)
        os.chmod(tmp, 0o755)
        os.replace(tmp, target)
    _materialized[a.sha256] = str(target)
    return str(target)


def _text(v: Any) -> str:
    """A parameter value as rehab-cosim's --set reads it."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def command(
    run: Run, cosim: str, controller: str, leg: str, scenario_file: str | None
) -> list[str]:
    """The rehab-cosim command line of one run (every name qualified: no ambiguity). A run of a
    built-in scenario has its `leg.scenario` among its leg parameters, and no scenario file."""
    cmd = [cosim, "--controller", controller, "--leg", leg, "--stop", repr(float(run.stop))]
    if run.step is not None:
        cmd += ["--step", repr(float(run.step))]
    if run.coupling is not None:
        cmd += ["--coupling", run.coupling]
    for name, v in run.controller.items():
        cmd += ["--set", f"controller.{name}={_text(v)}"]
    for name, v in run.leg.items():
        cmd += ["--set", f"leg.{name}={_text(v)}"]
    if run.builtin_scenario is None:
        if scenario_file is None:
            raise ValueError("a run of a generated patient needs its scenario file")
        cmd += ["--set", f"leg.scenario={scenario_file}"]
    return cmd


def base_row(run: Run) -> dict[str, Any]:
    row: dict[str, Any] = {
        "key": run.key,
        "index": run.index,
        "patient_id": run.patient_id,
        "leg_id": run.leg_id,
        **run.patient,
        "stop": run.stop,
        "step": run.step if run.step is not None else "",
    }
    row.update({f"controller.{k}": v for k, v in run.controller.items()})
    row.update({f"leg.{k}": v for k, v in run.leg.items()})
    row.update({f"loop.{k}": v for k, v in run.loop.items()})
    return row


def error_row(run: Run, message: str) -> dict[str, Any]:
    row = base_row(run)
    row.update(status="error", error=message, worker=socket.gethostname())
    return row


def summary_row(run: Run, summary: dict[str, Any]) -> dict[str, Any]:
    """The table row of a finished run."""
    row = base_row(run)
    row.update(status="ok", error="")
    for f in (*SCALAR_FIELDS, *OPTIONAL_FIELDS):
        row[f] = summary.get(f)
    if "max_abs_dq" in summary and summary["max_abs_dq"] is None:
        # JSON has no NaN: rehab-cosim writes a reading that was not finite as null
        row["max_abs_dq"] = math.nan
    row["stopped"] = int((summary.get("safety_stop_count") or 0) > 0)
    for m in SHARE_FIELDS:
        row[f"share_{m}"] = summary["mode_share"][m]
    per_cycle = summary.get("rms_e_per_cycle") or []
    row["rms_e_last_cycle"] = per_cycle[-1] if per_cycle else None
    # Lists go into one cell as JSON, so the table stays one row per run.
    row["rms_e_per_cycle"] = json.dumps(per_cycle)
    row["supervisor_events"] = " | ".join(summary.get("supervisor_events") or [])
    row["wall_s"] = summary.get("wall_s")
    row["worker"] = socket.gethostname()
    return row


def run_one(run: Run, tools: Tools) -> dict[str, Any]:
    """Run one co-simulation and return its row (an error row if it failed)."""
    t0 = time.perf_counter()
    here = platform_tuple()
    if here not in tools.cosim:
        return error_row(
            run,
            f"this worker is {here}, and the sweep has no rehab-cosim for it (it has "
            f"{', '.join(sorted(tools.cosim))}): cross-build one (cargo zigbuild --release "
            f"-p rehab-cosim --target <its Rust target>) and pass --cosim-for {here}=PATH",
        )
    try:
        cosim = _local_path(tools.cosim[here])
        controller = _local_path(tools.controller)
        leg = _local_path(tools.leg)
    except OSError as e:
        return error_row(run, f"cannot place the tools on this worker: {e}")
    with tempfile.TemporaryDirectory(prefix="rehab-sweep-") as tmp:
        scenario_file = None
        if run.builtin_scenario is None:
            scenario_file = os.path.join(tmp, f"patient-{run.key}.toml")
            with open(scenario_file, "w") as f:
                f.write(scenario_toml(run))
        cmd = command(run, cosim, controller, leg, scenario_file)
        try:
            done = subprocess.run(cmd, capture_output=True, text=True, timeout=run.timeout)
        except subprocess.TimeoutExpired:
            return error_row(run, f"timed out after {run.timeout} s")
        except OSError as e:
            return error_row(run, f"cannot start rehab-cosim ({cosim}): {e}")
    if done.returncode != 0:
        # rehab-cosim's own message: the last "rehab-cosim: error: ..." block of stderr.
        err = done.stderr.strip()
        at = err.rfind("rehab-cosim: error: ")
        message = err[at + len("rehab-cosim: error: ") :] if at >= 0 else err
        return error_row(run, f"exit {done.returncode}: {message or 'no message'}")
    try:
        summary = json.loads(done.stdout)
    except json.JSONDecodeError as e:
        return error_row(run, f"unreadable summary ({e}): {done.stdout[:200]!r}")
    row = summary_row(run, summary)
    row["wall_s"] = time.perf_counter() - t0
    return row
