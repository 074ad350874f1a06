"""The paper's figures, drawn from a run's CSV, and the figure of a trajectory table.

    python scripts/figures.py target/fmu/paper.csv target/fmu/figures [target/fmu/gait_weak.csv]

The CSV has the columns of `rehab_fmu::report::COLUMNS` (as `cargo run --release -p fmu-build`
and `rehab-sim --csv` write it). The bounds drawn (a, b, c, d, the r-bounds, T) come from
`<stem>_params.csv` beside the CSV when it exists (fmu-build writes it from the controller it
ran), else from Table 1. One PNG per figure of the paper, and `figures.txt` (file TAB caption).

The PNGs are deterministic: matplotlib's built-in defaults and fonts (no user style), fixed size
and dpi, and no software or time metadata, so the same run gives the same bytes.

With a third CSV (fmu-build --figures writes it: the weak patient on `trajectory = gait.csv`,
120 s), `trajectory_gait.png` shows that run's q_d against q, and is listed last.
"""

import csv
import math
import pathlib
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Patch
except (
    ImportError
) as exc:  # the error a user sees when the venv is missing its packages
    sys.exit(
        f"figures.py needs numpy and matplotlib ({exc}). Make the project's Python "
        "environment with `python3 -m venv .venv && .venv/bin/pip install -r "
        "tests/python/requirements.txt` and run this script with .venv/bin/python."
    )

# Table 1 of the paper (used when the run wrote no parameter file).
TABLE1 = {
    "a": math.pi / 12,
    "b": math.pi / 18,
    "c": -0.1,
    "d": -0.4,
    "r_par_min": -2.0,
    "r_par_max": -1.0,
    "r_ort_min": 0.1,
    "r_ort_max": 0.5,
    "T": 10.0,
}

MODES = {
    0: ("safety-stop", "#d62728"),
    1: ("robot-dominant", "#1f77b4"),
    2: ("patient-dominant", "#2ca02c"),
}
DPI = 100
SIZE = (11.0, 7.5)


def load(csv_path):
    """The CSV as a dict of numpy arrays, one per column."""
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    names, data = rows[0], np.array(rows[1:], dtype=float)
    return {n: data[:, i] for i, n in enumerate(names)}


def load_params(csv_path):
    """Bounds of the run: `<stem>_params.csv` beside the CSV, else Table 1."""
    params = dict(TABLE1)
    path = pathlib.Path(csv_path)
    side = path.with_name(path.stem + "_params.csv")
    if side.is_file():
        with open(side, newline="") as f:
            for row in list(csv.reader(f))[1:]:
                if row and row[0] in params:
                    params[row[0]] = float(row[1])
    return params


def per_cycle(run):
    """Per task cycle j: the values the controller used in it (r_j, η_j, γ_j are set at the
    boundary), λ_min(L) at the cycle's last sample (as the per-cycle table prints it) and the
    mode that held most of the cycle."""
    j = run["cycle"].astype(int)
    out = {
        k: [] for k in ("j", "r_par", "r_ort", "eta", "gamma", "lambda_min_L", "mode")
    }
    for c in np.unique(j):
        idx = np.nonzero(j == c)[0]
        first, last = idx[0], idx[-1]
        out["j"].append(c)
        for k in ("r_par", "r_ort", "eta", "gamma"):
            out[k].append(run[k][first])
        out["lambda_min_L"].append(run["lambda_min_L"][last])
        out["mode"].append(
            np.bincount(run["mode"][idx].astype(int), minlength=3).argmax()
        )
    return {k: np.array(v) for k, v in out.items()}


def shade_time(ax, run):
    """Shade the modes over time."""
    t, mode = run["time"], run["mode"].astype(int)
    edges = np.nonzero(np.diff(mode))[0] + 1
    starts = np.concatenate(([0], edges))
    ends = np.concatenate((edges, [len(t) - 1]))
    for s, e in zip(starts, ends):
        ax.axvspan(t[s], t[e], color=MODES[mode[s]][1], alpha=0.12, lw=0)


def shade_cycles(ax, cyc):
    """Shade each cycle by its main mode."""
    for j, m in zip(cyc["j"], cyc["mode"]):
        ax.axvspan(j - 0.5, j + 0.5, color=MODES[int(m)][1], alpha=0.12, lw=0)


def finish(fig):
    """Lay out the figure and add the legend of the mode shading at the bottom."""
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    handles = [Patch(color=c, alpha=0.3, label=n) for n, c in MODES.values()]
    fig.legend(handles=handles, loc="lower center", ncol=3, frameon=False)
    return fig


def new_figure(title, nrows, ncols=1, **kw):
    fig, axes = plt.subplots(nrows, ncols, figsize=SIZE, squeeze=False, **kw)
    fig.suptitle(title)
    return fig, axes


def zoom(ax, run, lo, hi):
    """Limit an axis to [lo, hi] seconds and fit y to the lines in it."""
    ax.set_xlim(lo, hi)
    ys = []
    for line in ax.get_lines():
        x, y = np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)
        if len(x) > 2:
            ys.append(y[(x >= lo) & (x <= hi)])
    ys = np.concatenate(ys) if ys else np.array([])
    if ys.size:
        pad = 0.08 * (ys.max() - ys.min() or 1.0)
        ax.set_ylim(ys.min() - pad, ys.max() + pad)


def fig06(run, p, cyc):
    fig, ax = new_figure(
        "Fig 6: interaction force evaluation per task cycle", 2, sharex=True
    )
    a0, a1 = ax[0, 0], ax[1, 0]
    for a in (a0, a1):
        shade_cycles(a, cyc)
    a0.plot(cyc["j"], cyc["r_par"], "o-", color="k", label="$r_j^{par}$")
    a0.axhline(p["r_par_min"], color="C1", ls="--", label="$r_{min}^{par}$")
    a0.axhline(p["r_par_max"], color="C3", ls="--", label="$r_{max}^{par}$")
    a0.axhline(p["c"], color="C4", ls=":", label="c")
    a0.axhline(p["d"], color="C5", ls=":", label="d")
    a0.set_ylabel("$r_j^{par}$ [N]")
    a0.legend(loc="upper left", ncol=5, fontsize="small")
    a1.plot(cyc["j"], cyc["r_ort"], "o-", color="k", label="$r_j^{ort}$")
    for s in (1, -1):
        a1.axhline(
            s * p["r_ort_min"],
            color="C1",
            ls="--",
            label="$\\pm r_{min}^{ort}$" if s > 0 else None,
        )
        a1.axhline(
            s * p["r_ort_max"],
            color="C3",
            ls="--",
            label="$\\pm r_{max}^{ort}$" if s > 0 else None,
        )
    a1.set_ylabel("$r_j^{ort}$ [N]")
    a1.set_xlabel("task cycle j (r_j is the mean over cycle j-1; r_1 from Table 1)")
    a1.legend(loc="upper left", ncol=3, fontsize="small")
    return fig


def fig08(run, p, cyc):
    fig, ax = new_figure("Fig 8: mode, $\\alpha$ and $\\beta$", 4)
    t = run["time"]
    for a in ax[:, 0]:
        shade_time(a, run)
    ax[0, 0].step(t, run["mode"], where="post", color="k")
    ax[0, 0].set_yticks([0, 1, 2], ["stop", "robot", "patient"])
    ax[0, 0].set_ylabel("mode")
    ax[1, 0].plot(t, run["alpha"], color="C0")
    ax[1, 0].set_ylabel("$\\alpha$ [1]")
    ax[2, 0].plot(t, run["beta"], color="C3")
    ax[2, 0].set_ylabel("$\\beta$ [1]")
    a = ax[3, 0]
    a.plot(t, run["alpha"], color="C0", label="$\\alpha$")
    a.plot(t, run["beta"], color="C3", label="$\\beta$")
    a.set_xlim(3.0, 9.0)
    a.set_ylim(-0.05, 1.05)
    a.set_ylabel("[1]")
    a.set_title("leaving the initial safety-stop", fontsize="small")
    a.legend(loc="center right", fontsize="small")
    for a in ax[:3, 0]:
        a.set_xlim(t[0], t[-1])
    ax[2, 0].set_xlabel("t [s]")
    ax[3, 0].set_xlabel("t [s]")
    return fig


def fig_error(run, p, cyc):
    fig = plt.figure(figsize=SIZE)
    fig.suptitle("Figs 9B, 10A, 11A, 13A: tracking error e = $q_d - q$ with a and b")
    grid = fig.add_gridspec(3, 2)
    t = run["time"]
    e1, e2 = run["q_des1"] - run["q1"], run["q_des2"] - run["q2"]
    windows = [
        ("9B: robot-dominant, cycles 1-8", 4.0, 80.0),
        ("10A: into patient-dominant", 75.0, 180.0),
        ("11A: robot-dominant again", 180.0, 240.0),
        ("13A: the push and the stop", 265.0, 280.0),
    ]
    top = fig.add_subplot(grid[0, :])
    axes = [top] + [fig.add_subplot(grid[1 + i // 2, i % 2]) for i in range(4)]
    for a in axes:
        shade_time(a, run)
        a.plot(t, e1, color="C0", lw=0.8, label="$e_1$")
        a.plot(t, e2, color="C1", lw=0.8, label="$e_2$")
        a.plot(t, run["e_norm"], color="k", lw=1.0, label="$\\|e\\|$")
        a.axhline(p["a"], color="C3", ls="--", label="a")
        a.axhline(p["b"], color="C4", ls=":", label="b")
        a.set_ylabel("[rad]")
    top.set_xlim(t[0], t[-1])
    top.legend(loc="upper center", ncol=5, fontsize="small")
    for a, (title, lo, hi) in zip(axes[1:], windows):
        a.set_title(title, fontsize="small")
        zoom(a, run, lo, hi)
    for a in axes[3:]:
        a.set_xlabel("t [s]")
    return fig


def fig09a(run, p, cyc):
    fig, ax = new_figure(
        "Fig 9A: $\\eta_j$, $\\gamma_j$ and $\\lambda_{min}(L)$ per task cycle",
        3,
        sharex=True,
    )
    for a in ax[:, 0]:
        shade_cycles(a, cyc)
    ax[0, 0].plot(cyc["j"], cyc["eta"], "o-", color="C0")
    ax[0, 0].set_ylabel("$\\eta_j$ [1]")
    ax[1, 0].plot(cyc["j"], cyc["gamma"], "o-", color="C1")
    ax[1, 0].set_ylabel("$\\gamma_j$ [1]")
    ax[2, 0].plot(cyc["j"], cyc["lambda_min_L"], "o-", color="C2")
    ax[2, 0].set_ylabel("$\\lambda_{min}(L)$ [N.m.s/rad]")
    ax[2, 0].set_xlabel("task cycle j ($\\lambda_{min}(L)$ at the end of the cycle)")
    return fig


def fig_gains(run, p, cyc):
    fig, ax = new_figure(
        "Figs 9C-D, 11C-E: learned impedance and compensation", 3, sharex=True
    )
    t = run["time"]
    for a, col, label in zip(
        ax[:, 0],
        ("K_norm", "D_norm", "tauc_norm"),
        ("$\\|K\\|$ [N.m/rad]", "$\\|D\\|$ [N.m.s/rad]", "$\\|\\tau_c\\|$ [N.m]"),
    ):
        shade_time(a, run)
        a.plot(t, run[col], color="k", lw=0.8)
        a.set_ylabel(label)
        a.set_xlim(t[0], t[-1])
    ax[2, 0].set_xlabel("t [s]")
    return fig


def fig_speed(run, p, cyc):
    fig = plt.figure(figsize=SIZE)
    fig.suptitle("Figs 10C, 12: joint speed against $\\dot q_d + \\dot q_h$")
    grid = fig.add_gridspec(3, 2)
    t = run["time"]
    want = [run["dq_des1"] + run["dq_h1"], run["dq_des2"] + run["dq_h2"]]
    got = [run["dq1"], run["dq2"]]
    top = fig.add_subplot(grid[0, :])
    shade_time(top, run)
    top.plot(t, np.hypot(got[0] - want[0], got[1] - want[1]), color="k", lw=0.8)
    top.set_ylabel(
        "$\\|\\dot q - (\\dot q_d + \\dot q_h)\\|$\n[rad/s]", fontsize="small"
    )
    top.set_xlim(t[0], t[-1])
    windows = [("10C", 80.0, 100.0), ("12", 240.0, 260.0)]
    for col, (fig_no, lo, hi) in enumerate(windows):
        for joint in range(2):
            a = fig.add_subplot(grid[1 + joint, col])
            shade_time(a, run)
            a.plot(t, got[joint], color="k", lw=1.0, label=f"$\\dot q_{joint + 1}$")
            a.plot(
                t,
                want[joint],
                color="C1",
                ls="--",
                lw=1.0,
                label=f"$\\dot q_{{d{joint + 1}}} + \\dot q_{{h{joint + 1}}}$",
            )
            a.set_ylabel(f"joint {joint + 1} [rad/s]")
            a.set_title(
                f"Fig {fig_no}: patient-dominant, {lo:.0f}-{hi:.0f} s", fontsize="small"
            )
            a.legend(loc="upper right", fontsize="small")
            zoom(a, run, lo, hi)
            if joint == 1:
                a.set_xlabel("t [s]")
    return fig


def fig13c(run, p, cyc):
    fig, ax = new_figure(
        "Fig 13C: the push and the joint speed at the safety-stop", 3, sharex=True
    )
    t = run["time"]
    for a in ax[:, 0]:
        shade_time(a, run)
    ax[0, 0].plot(t, run["dq1"], color="C0", label="$\\dot q_1$")
    ax[0, 0].plot(t, run["dq2"], color="C1", label="$\\dot q_2$")
    ax[0, 0].plot(
        t, np.hypot(run["dq1"], run["dq2"]), color="k", label="$\\|\\dot q\\|$"
    )
    ax[0, 0].set_ylabel("joint speed [rad/s]")
    ax[0, 0].legend(loc="upper left", fontsize="small")
    ax[1, 0].plot(t, np.hypot(run["Fh_x"], run["Fh_y"]), color="k")
    ax[1, 0].set_ylabel("$\\|F_h\\|$ [N]")
    ax[2, 0].plot(t, np.hypot(run["tau1"], run["tau2"]), color="k")
    ax[2, 0].set_ylabel("$\\|\\tau\\|$ [N.m]")
    ax[2, 0].set_xlabel("t [s]")
    for a in ax[:, 0]:
        zoom(a, run, 265.0, 280.0)
    return fig


# (file, caption, function): one figure of ours per figure of the paper.
FIGURES = [
    (
        "fig06_evaluation.png",
        "Fig 6: r_par and r_ort per task cycle with their bounds, c and d",
        fig06,
    ),
    ("fig08_modes.png", "Fig 8: mode, alpha and beta over time", fig08),
    (
        "fig09b_10a_11a_13a_error.png",
        "Figs 9B, 10A, 11A, 13A: e and |e| with a and b",
        fig_error,
    ),
    (
        "fig09a_learning.png",
        "Fig 9A: eta_j, gamma_j and lambda_min(L) per task cycle",
        fig09a,
    ),
    ("fig09cd_11ce_gains.png", "Figs 9C-D, 11C-E: norms of K, D and tau_c", fig_gains),
    ("fig10c_12_speed.png", "Figs 10C, 12: joint speed against q'_d + q'_h", fig_speed),
    (
        "fig13c_stop.png",
        "Fig 13C: the push, and the joint speed at the safety-stop",
        fig13c,
    ),
]


def fig_trajectory(run):
    """q_d against q on a trajectory table: hip and knee over the first 20 s (the initial
    stop, its end, the first cycles) and over the last cycle, and |e| over the whole run."""
    fig = plt.figure(figsize=SIZE)
    fig.suptitle(
        "gait.csv: $q_d$ against $q$, weak patient (trajectory = gait.csv, 120 s)"
    )
    grid = fig.add_gridspec(3, 2)
    t = run["time"]
    in_last = run["cycle"] == run["cycle"][-1]
    last = (t[in_last][0], t[-1])
    deg = 180.0 / np.pi
    axes = []
    for row, (joint, name) in enumerate([("1", "hip $q_1$"), ("2", "knee $q_2$")]):
        for col, (lo, hi, title) in enumerate(
            [(t[0], 20.0, "the first 20 s"), (*last, "the last cycle")]
        ):
            a = fig.add_subplot(grid[row, col])
            shade_time(a, run)
            a.plot(
                t, run[f"q_des{joint}"] * deg, color="k", ls="--", lw=1.0, label="$q_d$"
            )
            a.plot(t, run[f"q{joint}"] * deg, color=f"C{row}", lw=1.0, label="$q$")
            a.set_ylabel(f"{name} [deg]")
            a.set_title(f"{name}, {title}", fontsize="small")
            if col == 0:  # where the path leaves room in the first 20 s
                where = "lower center" if row == 0 else "lower left"
                a.legend(loc=where, ncol=2, fontsize="small")
            zoom(a, run, lo, hi)
            axes.append(a)
    a = fig.add_subplot(grid[2, :])
    shade_time(a, run)
    a.semilogy(t, np.maximum(run["e_norm"], 1e-6), color="k", lw=0.8, label="$\\|e\\|$")
    a.set_xlim(t[0], t[-1])
    a.set_ylabel("$\\|q_d - q\\|$ [rad]")
    a.set_xlabel("t [s]")
    a.legend(loc="upper right", fontsize="small")
    for a in axes[2:]:
        a.set_xlabel("t [s]")
    return fig


TRAJECTORY = (
    "trajectory_gait.png",
    "gait.csv: q_d against q from a weak-patient run (trajectory = gait.csv, 120 s)",
)


def render_trajectory(run):
    """The trajectory table's figure as (file, caption, Figure)."""
    matplotlib.rcdefaults()
    return (*TRAJECTORY, finish(fig_trajectory(run)))


def render(run, params):
    """Every figure as (file, caption, matplotlib Figure), in the paper's order."""
    matplotlib.rcdefaults()  # no user style: the same data always gives the same picture
    cyc = per_cycle(run)
    return [
        (file, caption, finish(draw(run, params, cyc)))
        for file, caption, draw in FIGURES
    ]


def save(figures, out_dir):
    """Write the PNGs and figures.txt; returns the paths written."""
    out = pathlib.Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for file, _, fig in figures:
        fig.savefig(out / file, dpi=DPI, metadata={"Software": None})
        plt.close(fig)
        paths.append(out / file)
    (out / "figures.txt").write_text("".join(f"{f}\t{c}\n" for f, c, _ in figures))
    return paths


def main(argv):
    if len(argv) not in (2, 3):
        sys.exit("usage: figures.py RUN.csv OUT_DIR [TRAJECTORY_RUN.csv]")
    csv_path, out_dir = argv[:2]
    figures = render(load(csv_path), load_params(csv_path))
    if len(argv) == 3:
        figures.append(render_trajectory(load(argv[2])))
    paths = save(figures, out_dir)
    print(f"figures.py: wrote {len(paths)} figures into {out_dir}")


if __name__ == "__main__":
    main(sys.argv[1:])
