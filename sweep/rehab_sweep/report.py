"""Plots over a sweep's table, written as PNGs next to it:

- stop_rate.png    share of runs that entered safety-stop (after the start) against c and a
- mode_shares.png  mean time share of each mode, per controller setting
- rms_error.png    distribution of RMS |e| (whole run and last cycle), per controller setting
- peak_torque.png  distribution of peak |tau| per controller setting, and against f_par
- success_by_parameter.png  (a sweep of built-in patients, `leg.scenario`, only) the success
                   fraction (rehab_sweep.success) in bins of each varied leg parameter, one line
                   per patient; `success_markdown` tabulates the same

Only rows with status "ok" enter the figures; failed runs are counted in each title (in the
success figure a failed run counts as a failure, see rehab_sweep.success).
"""

from __future__ import annotations

import json
import math
from collections import defaultdict
from pathlib import Path
from typing import Any

from . import success as success_mod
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

    if any(success_mod.success(r) is not None for r in rows):
        written.append(out_dir / "success_by_parameter.png")
        _success_figure(plt, rows, written[-1])
    return written


# --- success per parameter -------------------------------------------------------------------

BINS = 5  # bins of a parameter with more distinct values than this (else one bin per value)
PATIENT_COLORS = {"weak": "#27ae60", "strong": "#2e86c1", "paper": "#c0392b"}
# Leg columns that are not a property of the leg: the patient itself, the noise's seed.
NOT_PARAMETERS = ("leg.scenario", "leg.noise_seed")
UNITS = {
    "m": "kg",
    "l": "m",
    "lc": "m",
    "I": "kg.m^2",
    "b": "N.m.s/rad",
    "fc": "N.m",
    "k": "N.m/rad",
    "noise_q": "rad",
    "noise_dq": "rad/s",
    "delay_steps": "steps",
}


def _group(col: str) -> str | None:
    """The UNITS entry of a leg column: its own name, or its family (m1 -> m, I2c -> I)."""
    name = col.split(".", 1)[1]
    if name in UNITS:
        return name
    for prefix in ("lc", "fc", "m", "l", "I", "b", "k"):  # m1, lc2, I1c, ...
        if name.startswith(prefix) and name[len(prefix) : len(prefix) + 1].isdigit():
            return prefix
    return None


def _unit(col: str) -> str:
    g = _group(col)
    return UNITS[g] if g else ""


def _panel_order(col: str) -> tuple[int, str]:
    """Leg parameters by family, in UNITS order (masses, lengths, ... delay), then the rest."""
    g = _group(col)
    return (list(UNITS).index(g) if g else len(UNITS), col)


def varied_leg_parameters(rows: list[dict[str, Any]]) -> list[str]:
    """The numeric leg columns that take more than one value, by family (see UNITS)."""
    cols = [c for c in (rows[0] if rows else {}) if c.startswith("leg.")]
    out = []
    for c in cols:
        if c in NOT_PARAMETERS:
            continue
        values = [_num(r.get(c)) for r in rows]
        if any(math.isnan(v) for v in values):
            continue
        if len(set(values)) > 1:
            out.append(c)
    return sorted(out, key=_panel_order)


def bins_of(values: list[float], n: int = BINS) -> list[tuple[float, float, str]]:
    """(low, high, label) bins of a parameter: one per value when it takes at most `n`
    (low = high), else about `n` of equal width with round edges over its range (each bin
    [low, high), the last one closed)."""
    from matplotlib.ticker import MaxNLocator

    distinct = sorted(set(values))
    if len(distinct) <= n:
        return [(v, v, f"{v:g}") for v in distinct]
    lo, hi = distinct[0], distinct[-1]
    edges = [float(e) for e in MaxNLocator(nbins=n).tick_values(lo, hi)]
    # The locator's edges cover [lo, hi]; drop the ones outside it with nothing in their bin.
    while len(edges) > 2 and edges[1] <= lo:
        edges.pop(0)
    while len(edges) > 2 and edges[-2] >= hi:
        edges.pop()
    last = len(edges) - 2
    return [
        (a, b, f"[{a:.3g}, {b:.3g}{']' if i == last else ')'}")
        for i, (a, b) in enumerate(zip(edges[:-1], edges[1:], strict=True))
    ]


def _in_bin(v: float, b: tuple[float, float, str], last: bool) -> bool:
    lo, hi, _ = b
    if lo == hi:
        return v == lo
    return lo <= v < hi or (last and v == hi)


def success_by_bin(
    rows: list[dict[str, Any]], col: str, n: int = BINS
) -> list[tuple[tuple[float, float, str], dict[str, tuple[int, int]]]]:
    """For each bin of `col`: {patient: (successes, runs)} over the rows a rule applies to,
    "all" included."""
    judged = [(r, success_mod.success(r)) for r in rows]
    judged = [(r, ok) for r, ok in judged if ok is not None]
    bins = bins_of([_num(r.get(col)) for r, _ in judged], n)
    out = []
    for i, b in enumerate(bins):
        cells: dict[str, list[int]] = defaultdict(lambda: [0, 0])
        for r, ok in judged:
            if _in_bin(_num(r.get(col)), b, i == len(bins) - 1):
                for who in (success_mod.patient(r), "all"):
                    cells[who][0] += int(bool(ok))
                    cells[who][1] += 1
        out.append((b, {k: (v[0], v[1]) for k, v in cells.items()}))
    return out


def _patients(rows: list[dict[str, Any]]) -> list[str]:
    names = {success_mod.patient(r) for r in rows if success_mod.success(r) is not None}
    return [p for p in success_mod.RULES if p in names] + sorted(
        p for p in names if p not in success_mod.RULES and p is not None
    )


def success_fractions(rows: list[dict[str, Any]]) -> dict[str, tuple[int, int]]:
    """{patient: (successes, runs)}, "all" included, over the rows a rule applies to."""
    out: dict[str, list[int]] = {p: [0, 0] for p in [*_patients(rows), "all"]}
    for r in rows:
        ok = success_mod.success(r)
        if ok is None:
            continue
        for who in (success_mod.patient(r), "all"):
            out[who][0] += int(ok)
            out[who][1] += 1
    return {k: (v[0], v[1]) for k, v in out.items()}


def _success_figure(plt: Any, rows: list[dict[str, Any]], path: Path) -> None:
    judged = [r for r in rows if success_mod.success(r) is not None]
    params = varied_leg_parameters(judged)
    patients = _patients(judged)
    ncols = min(4, max(1, len(params)))
    nrows = max(1, math.ceil(len(params) / ncols))
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(3.6 * ncols, 3.0 * nrows), constrained_layout=True, squeeze=False
    )
    flat = [ax for row in axes for ax in row]
    for ax, col in zip(flat, params, strict=False):
        cells = success_by_bin(judged, col)
        xs = [(b[0] + b[1]) / 2 for b, _ in cells]
        # The patients' points side by side around the bin's centre, so equal fractions do
        # not hide one another.
        dodge = 0.015 * ((max(xs) - min(xs)) or 1.0)
        for j, who in enumerate([*patients, "all"]):
            shift = (j - len(patients) / 2) * dodge if who != "all" else 0.0
            pts = [(x + shift, c[who]) for x, (_, c) in zip(xs, cells, strict=True) if who in c]
            if who == "all":
                for x, (_, n) in pts:  # runs in the bin
                    ax.annotate(
                        str(n), (x, 0.0), ha="center", va="bottom", fontsize=7, color="#7f8c8d"
                    )
            style = dict(color="black", ls="--", lw=1.0) if who == "all" else dict(ls="-")
            if who in PATIENT_COLORS:
                style["color"] = PATIENT_COLORS[who]
            xs_, ys_ = [x for x, _ in pts], [s / n for _, (s, n) in pts]
            ax.plot(xs_, ys_, marker="o", ms=4, label=who, **style)
        unit = _unit(col)
        ax.set_xlabel(col.split(".", 1)[1] + (f" [{unit}]" if unit else ""))
        ax.set_ylim(-0.05, 1.05)
        ax.grid(alpha=0.3)
    for ax in flat[len(params) :]:
        ax.axis("off")
    for row in axes:
        row[0].set_ylabel("success fraction")
    if params:
        handles, names = flat[0].get_legend_handles_labels()
        fig.legend(
            handles,
            names,
            loc="outside right upper",
            fontsize="small",
            title="patient\n(grey: runs\nper bin)",
            title_fontsize="x-small",
        )
    else:
        flat[0].text(0.5, 0.5, "no leg parameter varies", ha="center", transform=flat[0].transAxes)
    fr = success_fractions(judged)
    overall = ", ".join(f"{p} {s}/{n}" for p, (s, n) in fr.items())
    failed = sum(1 for r in judged if r.get("status") != "ok")
    extra = f"  ({failed} failed runs count as failures)" if failed else ""
    fig.suptitle(f"Success per leg parameter, bins of its range: {overall}{extra}")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _frac(s: int, n: int) -> str:
    return f"{s}/{n} ({100 * s / n:.0f} %)" if n else "0/0"


def success_markdown(
    rows: list[dict[str, Any]], worst: int = 10, min_runs: int = 3, max_failed: int = 30
) -> str:
    """Markdown: the success fraction per patient and overall, the `worst` parameter bins
    (fewest successes among the bins of at least `min_runs` runs of one patient), how the
    failed runs failed, and (the first `max_failed` of) those runs."""
    judged = [r for r in rows if success_mod.success(r) is not None]
    if not judged:
        raise ValueError("no row has a success rule (a sweep of built-in patients has)")
    out = ["| patient | legs | runs | successes |", "| --- | --- | --- | --- |"]
    for who, (s, n) in success_fractions(judged).items():
        these = judged if who == "all" else [r for r in judged if success_mod.patient(r) == who]
        nlegs = len({r.get("leg_id") for r in these})
        out.append(f"| {'**overall**' if who == 'all' else who} | {nlegs} | {n} | {_frac(s, n)} |")
    cells = []
    for col in varied_leg_parameters(judged):
        for b, by in success_by_bin(judged, col):
            for who, (s, n) in by.items():
                if who != "all" and n >= min_runs:
                    cells.append((s / n, -n, col, b[2], who, s, n))
    cells.sort(key=lambda c: (c[0], c[1], c[2], c[3], c[4]))
    out += ["", "Worst parameter bins (success fraction of one patient's runs in one bin):", ""]
    out += ["| parameter | bin | patient | successes |", "| --- | --- | --- | --- |"]
    for _, _, col, lab, who, s, n in cells[:worst]:
        unit = _unit(col)
        out.append(
            f"| {col.split('.', 1)[1]}{f' [{unit}]' if unit else ''} | {lab} | {who} | "
            f"{_frac(s, n)} |"
        )
    reasons: dict[tuple[str, str], int] = defaultdict(int)
    for r in judged:
        v = success_mod.judge(r)
        if not v.ok:
            reasons[(str(success_mod.patient(r)), v.kind)] += 1
    if reasons:
        out += ["", "How the runs that did not succeed failed:", ""]
        out += ["| patient | first condition failed | runs |", "| --- | --- | --- |"]
        for (who, kind), n in sorted(reasons.items(), key=lambda x: (-x[1], x[0])):
            out.append(f"| {who} | {kind} | {n} |")
        failed = [(r, success_mod.judge(r)) for r in judged]
        failed = [(r, v) for r, v in failed if not v.ok]
        out += ["", "The runs that did not succeed:", ""]
        out += ["| leg_id | patient | first condition failed | figures | key |"]
        out += ["| --- | --- | --- | --- | --- |"]
        for r, v in failed[:max_failed]:
            out.append(
                f"| {r.get('leg_id', '')} | {success_mod.patient(r)} | {v.kind} | "
                f"{v.detail.replace('|', '/')} | {r.get('key', '')} |"
            )
        if len(failed) > max_failed:
            out.append(f"| ... | {len(failed) - max_failed} more | | | |")
    return "\n".join(out) + "\n" + envelope_markdown(judged)


# --- the loop's envelope ---------------------------------------------------------------------

ENVELOPE_VALUES = 8  # an axis with more distinct values than this is cut into bins


def applied_delay(row: dict[str, Any]) -> float:
    """The leg's sensor delay in a row, s: `leg.delay_steps` (0 without it) communication
    steps of the row's `step` (the controller's default without it)."""
    n = _num(row.get("leg.delay_steps"))
    n = 0.0 if math.isnan(n) else n
    return round(n * loop_step(row), 12)


def loop_step(row: dict[str, Any]) -> float:
    """The communication step of a row, s."""
    h = _num(row.get("step"))
    return success_mod.DEFAULT_STEP if math.isnan(h) else h


def coupling(row: dict[str, Any]) -> str:
    """How the row's run was coupled: its `loop.coupling`, else rehab-cosim's default."""
    return str(row.get("loop.coupling") or row.get("coupling") or "gauss-seidel")


def _ms_axis(values: list[float]) -> list[tuple[float, float, str]]:
    """Bins of an axis in ms: one per value for at most ENVELOPE_VALUES, else about BINS."""
    ms = [round(v * 1e3, 9) for v in values]
    if len(set(ms)) <= ENVELOPE_VALUES:
        return [(v, v, f"{v:g}") for v in sorted(set(ms))]
    return bins_of(ms, BINS)


def envelope(
    rows: list[dict[str, Any]],
) -> dict[str, tuple[list[str], list[str], dict[tuple[str, str], dict[str, tuple[int, int]]]]]:
    """The success envelope of the rows a rule applies to, per coupling: (delay labels, step
    labels, {(delay label, step label): {patient: (successes, runs)}}, "all" included). The
    delay is the one the leg applied (`applied_delay`), the axes in ms."""
    judged = [(r, success_mod.success(r)) for r in rows]
    judged = [(r, ok) for r, ok in judged if ok is not None]
    delays = _ms_axis([applied_delay(r) for r, _ in judged])
    steps = _ms_axis([loop_step(r) for r, _ in judged])

    def where(v: float, axis: list[tuple[float, float, str]]) -> str:
        v = round(v * 1e3, 9)
        for i, b in enumerate(axis):
            if _in_bin(v, b, i == len(axis) - 1):
                return b[2]
        raise AssertionError(f"{v} ms lies in no bin of {axis}")

    out: dict[str, Any] = {}
    for name in sorted({coupling(r) for r, _ in judged}):
        cells: dict[tuple[str, str], dict[str, list[int]]] = defaultdict(
            lambda: defaultdict(lambda: [0, 0])
        )
        for r, ok in judged:
            if coupling(r) != name:
                continue
            cell = cells[(where(applied_delay(r), delays), where(loop_step(r), steps))]
            for who in (success_mod.patient(r), "all"):
                cell[who][0] += int(bool(ok))
                cell[who][1] += 1
        out[name] = (
            [b[2] for b in delays],
            [b[2] for b in steps],
            {k: {w: (v[0], v[1]) for w, v in c.items()} for k, c in cells.items()},
        )
    return out


def envelope_markdown(rows: list[dict[str, Any]]) -> str:
    """Markdown: per coupling, the success fraction in each cell of sensor delay x
    communication step, overall and per patient ("" when the rows have one cell only)."""
    env = envelope(rows)
    if sum(len(cells) for _, _, cells in env.values()) <= 1:
        return ""
    patients = _patients([r for r in rows if success_mod.success(r) is not None])
    out: list[str] = []
    for name, (delays, steps, cells) in env.items():
        for who in ["all", *patients]:
            title = "all patients" if who == "all" else f"`{who}`"
            out += [
                "",
                f"Envelope, {name} coupling, {title}: successes by the leg's sensor delay "
                "(leg.delay_steps x step) and the communication step:",
                "",
                "| delay (ms) \\ step (ms) | " + " | ".join(steps) + " |",
                "| --- |" + " --- |" * len(steps),
            ]
            for d in delays:
                line = []
                for h in steps:
                    c = cells.get((d, h), {}).get(who)
                    line.append(f"{c[0]}/{c[1]}" if c else "–")
                if any(x != "–" for x in line):
                    out.append(f"| {d} | " + " | ".join(line) + " |")
    return "\n".join(out) + "\n"


def per_cycle(row: dict[str, Any]) -> list[float]:
    """The RMS |e| of each cycle of a row (stored as a JSON list)."""
    v = row.get("rms_e_per_cycle") or "[]"
    return [float(x) for x in (json.loads(v) if isinstance(v, str) else v)]
