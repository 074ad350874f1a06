"""Plots over a sweep's table, written as PNGs next to it:

- stop_rate.png    share of runs that entered safety-stop (after the start) against c and a
- mode_shares.png  mean time share of each mode, per controller setting
- rms_error.png    distribution of RMS |e| (whole run and last cycle), per controller setting
- peak_torque.png  distribution of peak |tau| per controller setting, and against f_par

Only rows with status "ok" enter the figures; failed runs are counted in each title.
"""

from __future__ import annotations

import json
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

from . import table as table_mod

MODES = (
    ("share_safety_stop", "safety-stop", "#c0392b"),
    ("share_robot_dominant", "robot-dominant", "#2e86c1"),
    ("share_patient_dominant", "patient-dominant", "#27ae60"),
    ("share_other", "other", "#7f8c8d"),
)


def _num(v: Any) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def _sort_key(v: str) -> tuple:
    x = _num(v)
    return (0, x, "") if not math.isnan(x) else (1, 0.0, str(v))


def controller_columns(rows: list[dict[str, Any]]) -> list[str]:
    cols = sorted({k for r in rows for k in r if k.startswith("controller.")})
    # Only the ones that vary: a fixed value says nothing in a label.
    return [c for c in cols if len({str(r.get(c, "")) for r in rows}) > 1]


def setting(row: dict[str, Any], cols: list[str]) -> tuple[str, ...]:
    return tuple(str(row.get(c, "")) for c in cols)


def label(s: tuple[str, ...], cols: list[str]) -> str:
    if not cols:
        return "all runs"
    return " ".join(f"{c.split('.', 1)[1]}={v}" for c, v in zip(cols, s, strict=True))


def stop_rates(
    rows: list[dict[str, Any]], x: str, by: str | None
) -> dict[str, dict[str, tuple[int, int]]]:
    """{value of `by`: {value of `x`: (runs that stopped, runs)}} over the ok rows; a column
    the table does not have reads as one value, "default"."""
    out: dict[str, dict[str, list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    for r in rows:
        if r.get("status") != "ok":
            continue
        xv = str(r.get(x, "default") or "default")
        bv = str(r.get(by, "default") or "default") if by else ""
        cell = out[bv][xv]
        cell[0] += int(_num(r.get("stopped")) > 0)
        cell[1] += 1
    return {b: {k: (v[0], v[1]) for k, v in d.items()} for b, d in out.items()}


def _title(ax_or_fig: Any, text: str, failed: int) -> None:
    extra = f"  ({failed} failed runs left out)" if failed else ""
    ax_or_fig.suptitle(text + extra)


def _rate_panel(ax, rows, x: str, by: str) -> None:
    rates = stop_rates(rows, x, by)
    for b in sorted(rates, key=_sort_key):
        xs = sorted(rates[b], key=_sort_key)
        ys = [rates[b][v][0] / rates[b][v][1] for v in xs]
        positions = [_num(v) for v in xs]
        if any(math.isnan(p) for p in positions):
            positions = list(range(len(xs)))
            ax.set_xticks(positions, xs)
        name = by.split(".", 1)[1]
        ax.plot(positions, ys, "o-", label=f"{name} = {b}")
    ax.set_xlabel(
        x.split(".", 1)[1] + (" [N]" if x.endswith(".c") else " [rad]" if x.endswith(".a") else "")
    )
    ax.set_ylabel("share of runs with a safety-stop")
    ax.set_ylim(-0.05, 1.05)
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")


def write(table_path: str | Path, out_dir: str | Path | None = None) -> list[Path]:
    """Write the four PNGs for the table at `table_path`; returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    table_path = Path(table_path)
    out_dir = Path(out_dir) if out_dir else table_path.parent
    out_dir.mkdir(parents=True, exist_ok=True)
    _, rows = table_mod.read(table_path)
    if not rows:
        raise ValueError(f"{table_path}: no rows to report on")
    ok = [r for r in rows if r.get("status") == "ok"]
    failed = len(rows) - len(ok)
    cols = controller_columns(ok or rows)
    settings = sorted({setting(r, cols) for r in ok}, key=lambda s: [_sort_key(v) for v in s])
    labels = [label(s, cols) for s in settings]
    groups = {s: [r for r in ok if setting(r, cols) == s] for s in settings}
    written = []

    # Stop rate against c and a.
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    _rate_panel(axes[0], rows, "controller.c", "controller.a")
    _rate_panel(axes[1], rows, "controller.a", "controller.c")
    _title(fig, f"{len(ok)} runs: safety-stop rate against c and a", failed)
    written.append(out_dir / "stop_rate.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    width = max(6.0, 0.55 * len(settings) + 3)
    # Mode shares.
    fig, ax = plt.subplots(figsize=(width, 4.5), constrained_layout=True)
    bottom = [0.0] * len(settings)
    for col, name, color in MODES:
        means = [sum(_num(r.get(col)) for r in groups[s]) / len(groups[s]) for s in settings]
        if col == "share_other" and not any(means):
            continue
        ax.bar(range(len(settings)), means, bottom=bottom, label=name, color=color)
        bottom = [b + m for b, m in zip(bottom, means, strict=True)]
    ax.set_xticks(range(len(settings)), labels, rotation=35, ha="right", fontsize="small")
    ax.set_ylabel("mean share of the run's time")
    ax.set_ylim(0, 1)
    ax.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.0, 0.5))
    _title(fig, "Time in each mode, per controller setting", failed)
    written.append(out_dir / "mode_shares.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    # RMS error distributions.
    fig, axes = plt.subplots(1, 2, figsize=(max(11.0, 2 * width), 4.5), constrained_layout=True)
    for ax, col, what in (
        (axes[0], "rms_e", "RMS |e| over the run [rad]"),
        (axes[1], "rms_e_last_cycle", "RMS |e| of the last cycle [rad]"),
    ):
        data = [[_num(r.get(col)) for r in groups[s]] for s in settings]
        ax.boxplot(data, showfliers=True)
        ax.set_xticks(
            range(1, len(settings) + 1), labels, rotation=35, ha="right", fontsize="small"
        )
        ax.set_ylabel(what)
        ax.grid(alpha=0.3, axis="y")
    _title(fig, "Tracking error across the population", failed)
    written.append(out_dir / "rms_error.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)

    # Peak torque.
    fig, axes = plt.subplots(1, 2, figsize=(max(11.0, 2 * width), 4.5), constrained_layout=True)
    axes[0].boxplot([[_num(r.get("peak_tau")) for r in groups[s]] for s in settings])
    axes[0].set_xticks(
        range(1, len(settings) + 1), labels, rotation=35, ha="right", fontsize="small"
    )
    axes[0].set_ylabel("peak |tau| [N.m]")
    axes[0].grid(alpha=0.3, axis="y")
    for s, name in zip(settings, labels, strict=True):
        axes[1].scatter(
            [_num(r.get("f_par")) for r in groups[s]],
            [_num(r.get("peak_tau")) for r in groups[s]],
            s=14,
            label=name,
        )
    axes[1].set_xlabel("patient effort along the path f_par [N]")
    axes[1].set_ylabel("peak |tau| [N.m]")
    axes[1].grid(alpha=0.3)
    if len(settings) <= 12:
        axes[1].legend(fontsize="x-small")
    _title(fig, "Peak actuation torque", failed)
    written.append(out_dir / "peak_torque.png")
    fig.savefig(written[-1], dpi=110)
    plt.close(fig)
    return written


def per_cycle(row: dict[str, Any]) -> list[float]:
    """The RMS |e| of each cycle of a row (stored as a JSON list)."""
    v = row.get("rms_e_per_cycle") or "[]"
    return [float(x) for x in (json.loads(v) if isinstance(v, str) else v)]
