"""The two packaged FMUs loaded by fmpy's FMU2Slave and coupled as the interface contract says (Gauss-Seidel,
1 ms, through examples/cosim_fmpy.py): the run equals the Rust harness's paper run (the main
command's target/fmu/paper.csv) on every column, the controller leaves safety-stop at
t = 4.435 s and the run shows the paper's mode sequence."""

import numpy as np

from conftest import first_exit, segments


def test_same_columns_as_the_rust_harness(rust_paper, fmpy_paper):
    names, rows, _ = rust_paper
    got_names, got = fmpy_paper
    assert got_names == names
    assert got.shape == rows.shape


def test_equals_the_rust_harness_run_to_1e_9_on_every_column(rust_paper, fmpy_paper):
    names, rows, _ = rust_paper
    _, got = fmpy_paper
    # the same binaries driven by the same calls: only the CSV's number printing could differ,
    # and it prints the shortest round-trip form
    worst = np.abs(got - rows).max(axis=0)
    bad = {n: w for n, w in zip(names, worst) if not w <= 1e-9}
    assert not bad, bad
    # not trivially equal: the run moves
    assert np.ptp(rows[:, names.index("q1")]) > 0.3


def test_leaves_safety_stop_at_4_435_s(fmpy_paper):
    names, got = fmpy_paper
    assert got[0, names.index("mode")] == 0
    exit_t = first_exit(got[:, 0], got[:, names.index("beta")])
    assert abs(exit_t - 4.435) <= 0.01, exit_t


def test_shows_the_paper_mode_sequence(fmpy_paper):
    names, got = fmpy_paper
    segs = segments(got[:, 0], got[:, names.index("mode")])
    assert [s[0] for s in segs] == [0, 1, 2, 1, 2, 0], segs
    for mode, start, end in segs[1:5]:
        assert end - start >= 10.0, (mode, start, end)
