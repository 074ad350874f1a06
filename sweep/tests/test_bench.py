"""The benchmark, small: it measures all three ways and the fmpy loop agrees with rehab-cosim."""

from __future__ import annotations

import pytest

from rehab_sweep import bench


def test_the_benchmark_measures_and_the_fmpy_loop_agrees(tools):
    pytest.importorskip("fmpy")
    lines = []
    result = bench.run(
        runs=6,
        stop=10.0,
        workers=2,
        fmpy_runs=2,
        log=lines.append,
        **{k: tools[k] for k in ("cosim", "controller", "leg")},
    )
    for k in (
        "serial_runs_per_s",
        "dask_runs_per_s",
        "dask_runs_per_s_with_startup",
        "fmpy_runs_per_s",
    ):
        assert result[k] > 0, k
    assert result["dask_equals_serial"] is True
    # Both couplings of the same FMUs give the same summary, to the last digit or nearly.
    assert result["fmpy_differences"] == {}
    # how much faster the native runner is stays a benchmark figure (README), not a test
    assert any("fmpy" in line for line in lines)


def test_agree_notices_a_difference():
    row = {
        "steps": "10",
        "safety_stop_count": "0",
        "share_safety_stop": "0.5",
        "share_robot_dominant": "0.5",
        "share_patient_dominant": "0.0",
        "peak_tau": "3.0",
        "rms_e_per_cycle": "[0.1, 0.2]",
    }
    same = {
        "steps": 10,
        "safety_stop_count": 0,
        "share_safety_stop": 0.5,
        "share_robot_dominant": 0.5,
        "share_patient_dominant": 0.0,
        "peak_tau": 3.0,
        "rms_e_per_cycle": [0.1, 0.2],
    }
    assert bench.agree(same, row) == []
    assert bench.agree({**same, "rms_e_per_cycle": [0.1, 0.21]}, row)
    assert bench.agree({**same, "steps": 11}, row)
    assert bench.agree({**same, "peak_tau": 3.1}, row)
