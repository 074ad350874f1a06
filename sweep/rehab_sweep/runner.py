"""Running a sweep on Dask: a LocalCluster by default, any scheduler with `scheduler=`.

Each run is one task (`task.run_one`) that returns its row. Rows are appended to the table as
they arrive, so an interrupt keeps what finished; a run whose task raised, or whose worker died
more often than the scheduler allows (`distributed.scheduler.allowed-failures`), becomes an
error row. A worker that dies mid-run is restarted by its nanny and the scheduler runs its
tasks again elsewhere: a lost worker loses no run.
"""

from __future__ import annotations

import logging
import os
import shutil
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from . import task
from .spec import Run, Sweep
from .table import Table


def repo_root(start: Path | None = None) -> Path | None:
    """The workspace this package sits in (the directory with rehab-cosim/), if any."""
    here = (start or Path(__file__)).resolve()
    for d in [here, *here.parents]:
        if (d / "rehab-cosim" / "Cargo.toml").is_file():
            return d
    return None


def target_dir(root: Path) -> Path:
    env = os.environ.get("CARGO_TARGET_DIR")
    return (root / env) if env else root / "target"


def find_cosim(explicit: str | None = None) -> str:
    """The rehab-cosim binary: `explicit`, $REHAB_COSIM, the workspace's release build, or PATH."""

    def runnable(c: str | None) -> bool:
        return bool(c) and os.path.isfile(c) and os.access(c, os.X_OK)

    if explicit:
        if not runnable(explicit):
            raise FileNotFoundError(f"--cosim {explicit}: not an executable file")
        return os.path.abspath(explicit)
    candidates = [os.environ.get("REHAB_COSIM")]
    for base in (repo_root(), repo_root(Path.cwd())):
        if base:
            candidates.append(str(target_dir(base) / "release" / "rehab-cosim"))
    candidates.append(shutil.which("rehab-cosim"))
    for c in candidates:
        if runnable(c):
            return os.path.abspath(c)
    raise FileNotFoundError(
        "rehab-cosim not found: build it with `cargo build --release -p rehab-cosim`, "
        "or pass --cosim PATH (or set REHAB_COSIM)"
    )


def find_fmu(name: str, explicit: str | None = None) -> str:
    """`explicit`, else `<target>/fmu/<name>.fmu` of the workspace."""
    if explicit:
        if not os.path.isfile(explicit):
            raise FileNotFoundError(f"{explicit}: no such FMU")
        return os.path.abspath(explicit)
    for base in (repo_root(), repo_root(Path.cwd())):
        if base:
            p = target_dir(base) / "fmu" / f"{name}.fmu"
            if p.is_file():
                return str(p)
    raise FileNotFoundError(
        f"{name}.fmu not found: build the FMUs with "
        "`cargo run --release -p fmu-build -- --no-cosim`, or pass its path"
    )


def merged_note(sweep: Sweep) -> str:
    """What the loop settings that came out the same as another became."""
    n = sweep.loop_merged
    return (
        f"{n} [loop] setting{'s' if n != 1 else ''} ran as another: the leg delays by whole "
        "steps (delay_steps = round(delay / step)), and the same step, delay_steps and "
        "coupling are one run"
    )


@dataclass
class Outcome:
    """What a call of `run_sweep` did."""

    table: Path
    total: int  # runs in the sweep
    skipped: int  # already done before this call
    ran: int  # finished in this call (ok or error)
    failed: int  # of those, error rows
    rows: dict[str, dict[str, Any]] = field(default_factory=dict)  # the sweep's rows, by key

    @property
    def complete(self) -> bool:
        return self.skipped + self.ran == self.total


def make_client(scheduler: str | None = None, workers: int | None = None):
    """A Dask client: on `scheduler` if given, else on a new LocalCluster of `workers`
    single-threaded worker processes (each runs one rehab-cosim at a time)."""
    from distributed import Client, LocalCluster

    if scheduler:
        return Client(scheduler), None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(
        n_workers=n,
        threads_per_worker=1,
        processes=True,
        # The scheduler only talks to its own workers: keep it, and its HTTP endpoint (on a
        # free port, so two sweeps never collide), on the loopback interface.
        dashboard_address="127.0.0.1:0",
        host="127.0.0.1",
        # Workers' errors, not their warnings (a cancelled run after Ctrl-C is no news).
        silence_logs=logging.ERROR,
    )
    client = Client(cluster)
    client.register_plugin(IgnoreInterrupt())
    return client, cluster


class IgnoreInterrupt(WorkerPlugin):
    """Ctrl-C in a terminal interrupts every process of its group, a LocalCluster's workers
    (and their rehab-cosim runs) too. Only the client should handle it, by cancelling what is
    left and closing the cluster; so the workers ignore it (restarted ones included: the
    scheduler hands its plugins to every worker that joins)."""

    name = "rehab-sweep-ignore-interrupt"

    def setup(self, worker: Any) -> None:
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGINT, signal.SIG_IGN)
        # When the client closes the cluster, a worker's heartbeat can still be under way
        # as the scheduler goes: distributed then logs the closed connection with its
        # traceback. That is the shutdown, not a failed run (those come back as error rows).
        logging.getLogger("distributed.worker").addFilter(_heartbeat_at_shutdown)


def _heartbeat_at_shutdown(record: logging.LogRecord) -> bool:
    """False (drop the record) for a heartbeat that found the scheduler's connection closed."""
    from distributed.comm.core import CommClosedError

    exc = record.exc_info[1] if record.exc_info else None
    closed = isinstance(exc, CommClosedError) or isinstance(
        getattr(exc, "__cause__", None), CommClosedError
    )
    return not ("heartbeat" in record.getMessage() and closed)


def run_sweep(
    sweep: Sweep,
    out: str | Path,
    *,
    cosim: str | None = None,
    controller: str | None = None,
    leg: str | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    ship: bool | None = None,
    cosim_for: dict[str, str] | None = None,
    client: Any = None,
    progress: bool = True,
    on_row: Callable[[dict[str, Any], Any], None] | None = None,
    log: Callable[[str], None] = lambda m: print(m, file=sys.stderr),
) -> Outcome:
    """Run every run of `sweep` that `out` (the table, a CSV) does not already hold.

    `ship`: send the binary and the FMUs to the workers instead of passing paths (default:
    only with a remote `scheduler`). `cosim_for`: rehab-cosim binaries for other platforms
    than this one, by FMI 3.0 platform tuple; each worker runs the one for its platform. `client`: an existing Dask client to use (it is left
    open). `on_row(row, client)` is called in the client after each row is written.
    """
    from distributed import as_completed

    tools_paths = (
        find_cosim(cosim),
        find_fmu("RehabController", controller),
        find_fmu("Leg2Dof", leg),
    )
    out = Path(out)
    table = Table(out, task.columns(sweep.controller_names, sweep.leg_names, sweep.loop_names))
    order = [r.key for r in sweep.runs]
    done = table.done()
    todo: list[Run] = [r for r in sweep.runs if r.key not in done]
    skipped = len(sweep.runs) - len(todo)
    log(
        f"rehab-sweep: {sweep.name}: {len(sweep.runs)} runs"
        + (f" (a sample of {sweep.total})" if sweep.total != len(sweep.runs) else "")
        + f", {skipped} already in {out}, running {len(todo)}"
    )
    if sweep.loop_merged:
        log(f"rehab-sweep: {merged_note(sweep)}")
    outcome = Outcome(out, len(sweep.runs), skipped, 0, 0)
    if not todo:
        table.close(order)
        outcome.rows = {k: table.rows[k] for k in order if k in table.rows}
        return outcome

    own = None
    if client is None:
        client, own = make_client(scheduler, workers)
        log(
            f"rehab-sweep: Dask scheduler {client.scheduler.address}, "
            f"{len(client.nthreads())} workers"
        )
    if ship is None:
        ship = scheduler is not None
    make = task.Artifact.ship if ship else (lambda p: task.Artifact(Path(p).name, p))
    binaries = {task.platform_tuple(): tools_paths[0], **(cosim_for or {})}
    tools = task.Tools(
        {p: make(path) for p, path in binaries.items()}, make(tools_paths[1]), make(tools_paths[2])
    )
    if ship:
        # Once to every worker, not once per task.
        tools = client.scatter(tools, broadcast=True, hash=False)

    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(todo), desc=sweep.name, unit="run", file=sys.stderr)
    by_future = {}
    # Ctrl-C only sets a flag, checked between rows: a KeyboardInterrupt raised inside one of
    # Dask's blocking calls can leave its event loop half-way through a callback.
    interrupted = threading.Event()
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGINT, lambda *_: interrupted.set())
    try:
        for r in todo:
            fut = client.submit(task.run_one, r, tools, key=f"rehab-run-{r.key}", pure=False)
            by_future[fut] = r
        pending = as_completed(by_future)
        while not pending.is_empty():
            if interrupted.is_set():
                raise KeyboardInterrupt
            if not pending.has_ready():
                time.sleep(0.02)
                continue
            for fut in pending.next_batch(block=False):
                run = by_future[fut]
                try:
                    row = fut.result()
                except Exception as e:  # the task itself failed: KilledWorker, lost data, ...
                    row = task.error_row(run, f"{type(e).__name__}: {e}")
                table.append(row)
                outcome.ran += 1
                if row.get("status") != "ok":
                    outcome.failed += 1
                if bar is not None:
                    bar.update(1)
                    if outcome.failed:
                        bar.set_postfix(failed=outcome.failed)
                if on_row is not None:
                    on_row(row, client)
        table.close(order)
    except BaseException:
        # Interrupted: what finished is in the table already; the rest is cancelled.
        client.cancel(list(by_future))
        table.__exit__()
        raise
    finally:
        if bar is not None:
            bar.close()
        if own is not None:
            client.close()
            own.close()
        if previous is not None:
            signal.signal(signal.SIGINT, previous)
    outcome.rows = {k: table.rows[k] for k in order if k in table.rows}
    return outcome
