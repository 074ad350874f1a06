"""The paper's figures: `cargo run --release -p fmu-build -- --figures` renders them from its
run (scripts/figures.py, matplotlib) into target/fmu/figures/ and into documentation/figures/
of RehabController.fmu; the README shows them from docs/figures/. The last is the trajectory
table's: gait.csv's q_d against q from a weak-patient run (target/fmu/gait_weak.csv)."""

import csv
import re
import subprocess
import sys
import zipfile

import numpy as np
import pytest

import figures
from conftest import FMU_DIR, ROOT, built

FILES = [f for f, _, _ in figures.FIGURES]
TRAJECTORY = figures.TRAJECTORY[0]
ALL = FILES + [TRAJECTORY]
PNG = b"\x89PNG\r\n\x1a\n"


def png_size(data):
    assert data[:8] == PNG
    return int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")


def render_to(csv_path, out_dir):
    """Render a run's figures as the main command does; returns the Figure objects by file."""
    figs = figures.render(figures.load(csv_path), figures.load_params(csv_path))
    by_file = {f: fig for f, _, fig in figs}
    figures.save(figs, out_dir)
    return by_file


def line(fig, label, axis=0):
    """The data of the line labelled `label` on an axis of `fig`."""
    for ln in fig.axes[axis].get_lines():
        if ln.get_label() == label:
            return np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float)
    raise KeyError(label)


@pytest.fixture(scope="module")
def paper_figures(tmp_path_factory):
    """target/fmu/paper.csv rendered again: (Figure by file, the directory of the PNGs)."""
    out = tmp_path_factory.mktemp("paper_figures")
    return render_to(built("paper.csv"), out), out


def lines(fig):
    """Every line drawn in `fig`, as comparable data."""
    return [
        (
            tuple(np.asarray(ln.get_xdata(), float)),
            tuple(np.asarray(ln.get_ydata(), float)),
        )
        for ax in fig.axes
        for ln in ax.get_lines()
    ]


def test_the_main_command_rendered_every_figure():
    manifest = built("figures/figures.txt").read_text().splitlines()
    assert [m.split("\t")[0] for m in manifest] == ALL
    for f in ALL:
        size = png_size(built(f"figures/{f}").read_bytes())
        assert size == (figures.SIZE[0] * figures.DPI, figures.SIZE[1] * figures.DPI), f


def test_the_figures_are_drawn_from_the_runs_csv(paper_figures):
    # rendering target/fmu/paper.csv again gives the same bytes: they are that run's pictures
    _, again = paper_figures
    for f in FILES:
        assert (again / f).read_bytes() == built(f"figures/{f}").read_bytes(), f


def test_the_trajectory_figure_draws_gait_csv_against_the_leg(tmp_path):
    run = figures.load(built("gait_weak.csv"))
    figs = [figures.render_trajectory(run)]
    figures.save(figs, tmp_path)
    assert (tmp_path / TRAJECTORY).read_bytes() == built(f"figures/{TRAJECTORY}").read_bytes()
    fig = figs[0][2]
    # the run followed gait.csv: its q_d at t = 0 is the table's first row
    rows = [
        line.split(",")
        for line in (ROOT / "trajectories" / "gait.csv").read_text().splitlines()
        if line and not line.startswith("#")
    ][1:]
    assert run["time"][0] == 0.0
    assert run["q_des1"][0] == float(rows[0][1]) and run["q_des2"][0] == float(rows[0][2])
    assert run["time"][-1] > 119.9
    # each joint's panels draw the run's q_d and q in degrees
    for axis, joint in ((0, "1"), (1, "1"), (2, "2"), (3, "2")):
        t, qd = line(fig, "$q_d$", axis)
        _, q = line(fig, "$q$", axis)
        assert np.array_equal(t, run["time"])
        assert np.allclose(qd, np.degrees(run[f"q_des{joint}"]), rtol=0, atol=1e-12)
        assert np.allclose(q, np.degrees(run[f"q{joint}"]), rtol=0, atol=1e-12)
    # the weak patient tracks it: the last cycle's RMS |e| within 0.02 rad
    last = run["cycle"] == run["cycle"][-1]
    assert np.sqrt(np.mean(run["e_norm"][last] ** 2)) < 0.02


def test_the_controller_fmu_documents_them():
    with zipfile.ZipFile(built("RehabController.fmu")) as z:
        html = z.read("documentation/index.html").decode()
        for f in ALL:
            assert (
                z.read(f"documentation/figures/{f}")
                == built(f"figures/{f}").read_bytes()
            ), f
            assert f'<img src="figures/{f}"' in html, f


def test_the_readme_embeds_them():
    readme = (ROOT / "README.md").read_text()
    shown = re.findall(r"!\[[^\]]*\]\((docs/figures/[^)]+\.png)\)", readme)
    assert [s.split("/")[-1] for s in shown] == ALL
    for s in shown:
        data = (ROOT / s).read_bytes()
        assert png_size(data) == png_size(
            built(f"figures/{s.split('/')[-1]}").read_bytes()
        ), s


def test_a_changed_parameter_changes_the_figures(tmp_path, paper_figures):
    """The main command with the stop threshold a = 0.3 rad (tunable) instead of π/12."""
    out = tmp_path / "run"
    subprocess.run(
        [
            "cargo",
            "run",
            "--release",
            "--quiet",
            "-p",
            "fmu-build",
            "--",
            "--figures",
            "--set",
            "a=0.3",
            "--out",
            str(out),
        ],
        cwd=ROOT,
        check=True,
        stdout=subprocess.DEVNULL,
    )
    with open(out / "paper_params.csv") as f:
        params = dict(list(csv.reader(f))[1:])
    assert float(params["a"]) == 0.3
    # the PNGs it wrote are its own run's: rendering its CSV gives the same bytes ...
    figs = render_to(out / "paper.csv", tmp_path / "again")
    changed = []
    for f in FILES:
        new = (out / "figures" / f).read_bytes()
        assert (tmp_path / "again" / f).read_bytes() == new, f
        # ... and a figure differs from the paper run's exactly when the data it draws does
        same_data = lines(figs[f]) == lines(paper_figures[0][f])
        assert (new == built(f"figures/{f}").read_bytes()) == same_data, f
        changed += [] if same_data else [f]
    # a reaches everything drawn over time; the per-cycle learning (Fig 9A) may not move
    assert set(FILES) - set(changed) <= {"fig09a_learning.png"}, changed
    # the data drawn: the new bound, and beta as the new run has it (it leaves the stop earlier)
    _, a_line = line(figs["fig09b_10a_11a_13a_error.png"], "a")
    assert np.all(a_line == 0.3)
    run = figures.load(out / "paper.csv")
    t, beta = line(figs["fig08_modes.png"], "$\\beta$", axis=3)
    assert np.array_equal(t, run["time"]) and np.array_equal(beta, run["beta"])
    # the exit is where |q_d(t) - q0| first falls below the new a (Eq 8, 56), not at 4.435 s
    tt = np.arange(0.0, 10.0, 1e-3)
    w = 0.2 * np.pi
    e1 = np.pi / 6 - np.pi / 12 * np.cos(w * tt) - 7 * np.pi / 36
    e2 = -np.pi / 3 + np.pi / 9 * np.sin(w * tt) + 13 * np.pi / 36
    expected = tt[np.argmax(np.hypot(e1, e2) < 0.3)]
    assert abs(t[np.argmax(beta < 1)] - expected) <= 0.011, (
        t[np.argmax(beta < 1)],
        expected,
    )
    assert expected < 4.3


def test_figures_without_matplotlib_say_how_to_get_it(tmp_path):
    # -S: no site-packages, as in a Python without the venv's packages
    r = subprocess.run(
        [
            sys.executable,
            "-S",
            str(ROOT / "scripts" / "figures.py"),
            str(FMU_DIR / "paper.csv"),
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
    )
    assert r.returncode != 0
    assert (
        "python3 -m venv .venv" in r.stderr
        and "tests/python/requirements.txt" in r.stderr
    )


@pytest.mark.parametrize("file", FILES)
def test_every_figure_has_labelled_axes_and_mode_shading(file, paper_figures):
    fig = paper_figures[0][file]
    for ax in fig.axes:
        assert re.search(r"\[.+\]|mode", ax.get_ylabel()), (file, ax.get_ylabel())
        assert ax.patches, (file, "no mode shading")
    assert any(ax.get_xlabel() for ax in fig.axes), file
    assert [t.get_text() for t in fig.legends[0].get_texts()] == [
        "safety-stop",
        "robot-dominant",
        "patient-dominant",
    ]
