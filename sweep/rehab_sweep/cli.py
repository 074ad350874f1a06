"""`rehab-sweep`: virtual-patient population sweeps of rehab-cosim runs on Dask.

rehab-sweep run SWEEP.toml [--out DIR] [--scheduler ADDRESS] [--workers N] ...
rehab-sweep report DIR/runs.csv
rehab-sweep success DIR/runs.csv
rehab-sweep list SWEEP.toml
rehab-sweep bench [--runs N] [--stop S] [--workers W] [--fmpy-runs K]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from . import report, runner, spec


def _common(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--cosim",
        help="the rehab-cosim binary (default: the workspace's release "
        "build, $REHAB_COSIM, or rehab-cosim on PATH)",
    )
    p.add_argument("--controller", help="controller FMU (default: target/fmu/RehabController.fmu)")
    p.add_argument("--leg", help="leg FMU (default: target/fmu/Leg2Dof.fmu)")


def _platform_binary(text: str) -> tuple[str, str]:
    """`PLATFORM=PATH` of --cosim-for."""
    name, sep, path = text.partition("=")
    if not sep or not name or not path:
        raise ValueError(f"--cosim-for {text}: expected PLATFORM=PATH, e.g. aarch64-linux=cosim")
    if not Path(path).is_file():
        raise ValueError(f"--cosim-for {text}: {path} is not a file")
    return name, path


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="rehab-sweep", description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="command", required=True)

    r = sub.add_parser("run", help="run a sweep (only the runs its table does not have yet)")
    r.add_argument("sweep", help="the sweep description (TOML)")
    r.add_argument("--out", help="directory for runs.csv and the plots (default: ./<name>-results)")
    r.add_argument(
        "--scheduler",
        help="address of a Dask scheduler, e.g. tcp://host:8786 "
        "(default: a LocalCluster on this machine)",
    )
    r.add_argument(
        "--workers", type=int, help="LocalCluster worker processes (default: one per core)"
    )
    ship = r.add_mutually_exclusive_group()
    ship.add_argument(
        "--ship",
        dest="ship",
        action="store_true",
        default=None,
        help="send rehab-cosim and the FMUs to the workers (default with --scheduler)",
    )
    ship.add_argument(
        "--no-ship",
        dest="ship",
        action="store_false",
        help="workers use the paths as given (a shared file system)",
    )
    r.add_argument(
        "--cosim-for",
        action="append",
        default=[],
        metavar="PLATFORM=PATH",
        help="rehab-cosim for workers of another platform (an FMI 3.0 tuple such as "
        "aarch64-linux or x86_64-windows), cross-built for it; repeatable",
    )
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--no-report", action="store_true", help="do not write the plots")
    _common(r)

    p = sub.add_parser("report", help="write the plots of a sweep's table")
    p.add_argument("table", help="runs.csv of a sweep")
    p.add_argument("--out", help="directory for the PNGs (default: next to the table)")

    ok = sub.add_parser(
        "success",
        help="Markdown: success fraction per patient, the worst parameter bins "
        "(a sweep of built-in patients)",
    )
    ok.add_argument("table", help="runs.csv of a sweep")
    ok.add_argument("--worst", type=int, default=10, help="how many bins to list")

    ls = sub.add_parser("list", help="print the runs a sweep expands to")
    ls.add_argument("sweep")

    b = sub.add_parser("bench", help="runs/s: the Dask sweep, rehab-cosim serially, fmpy's loop")
    b.add_argument("--runs", type=int, default=48)
    b.add_argument("--stop", type=float, default=30.0)
    b.add_argument("--workers", type=int, default=2)
    b.add_argument("--fmpy-runs", type=int, default=3, help="runs through fmpy (0: skip)")
    b.add_argument("--json", help="also write the figures to this file")
    _common(b)
    return ap


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    try:
        if args.command == "run":
            sweep = spec.load(args.sweep)
            out = Path(args.out or f"{sweep.name}-results")
            outcome = runner.run_sweep(
                sweep,
                out / "runs.csv",
                cosim=args.cosim,
                controller=args.controller,
                leg=args.leg,
                scheduler=args.scheduler,
                workers=args.workers,
                ship=args.ship,
                cosim_for=dict(_platform_binary(a) for a in args.cosim_for),
                progress=not args.no_progress,
            )
            failed = [r for r in outcome.rows.values() if r.get("status") != "ok"]
            print(
                f"rehab-sweep: {outcome.table}: {outcome.total} runs, ran {outcome.ran} "
                f"now ({outcome.skipped} were done), {len(failed)} failed",
                file=sys.stderr,
            )
            for r in failed[:5]:
                print(f"  failed {r['key']}: {r.get('error')}", file=sys.stderr)
            if not args.no_report and len(failed) < len(outcome.rows):
                for png in report.write(outcome.table):
                    print(f"rehab-sweep: wrote {png}", file=sys.stderr)
        elif args.command == "report":
            for png in report.write(args.table, args.out):
                print(f"rehab-sweep: wrote {png}", file=sys.stderr)
        elif args.command == "success":
            from . import table

            _, rows = table.read(args.table)
            if not rows:
                raise ValueError(f"{args.table}: no rows to report on")
            print(report.success_markdown(rows, worst=args.worst), end="")
        elif args.command == "list":
            sweep = spec.load(args.sweep)
            for r in sweep.runs:
                print(
                    json.dumps(
                        {
                            "key": r.key,
                            "patient_id": r.patient_id,
                            "leg_id": r.leg_id,
                            "patient": r.patient,
                            "stop": r.stop,
                            "controller": r.controller,
                            "leg": r.leg,
                            **({"loop": r.loop} if r.loop else {}),
                        }
                    )
                )
            print(
                f"{len(sweep.runs)} runs"
                + (f" (a sample of {sweep.total})" if sweep.total != len(sweep.runs) else ""),
                file=sys.stderr,
            )
            if sweep.loop_merged:
                print(runner.merged_note(sweep), file=sys.stderr)
        elif args.command == "bench":
            from . import bench

            result = bench.run(
                args.runs,
                args.stop,
                args.workers,
                args.fmpy_runs,
                args.cosim,
                args.controller,
                args.leg,
            )
            if args.json:
                Path(args.json).write_text(json.dumps(result, indent=2) + "\n")
        return 0
    except spec.SpecError as e:
        print(f"rehab-sweep: error: {e}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as e:
        # a missing binary or FMU, an unreachable scheduler, an empty table
        print(f"rehab-sweep: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(
            "rehab-sweep: interrupted; the runs that finished are in the table: "
            "run the same command again to do the rest",
            file=sys.stderr,
        )
        return 130


if __name__ == "__main__":
    sys.exit(main())
