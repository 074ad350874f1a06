"""Each worker runs the rehab-cosim of its own platform: the FMUs carry every platform's
binary, rehab-cosim is a program for one."""

from __future__ import annotations

from pathlib import Path

from rehab_sweep import spec, task

HERE = Path(__file__).resolve().parent


def test_the_platform_tuple_is_fmi_3s_whatever_python_calls_the_machine():
    assert task.platform_tuple("x86_64", "linux") == "x86_64-linux"
    assert task.platform_tuple("aarch64", "linux") == "aarch64-linux"
    assert task.platform_tuple("AMD64", "win32") == "x86_64-windows"
    assert task.platform_tuple("x86", "win32") == "x86-windows"
    assert task.platform_tuple("arm64", "darwin") == "aarch64-darwin"
    assert task.platform_tuple("x86_64", "darwin") == "x86_64-darwin"


def test_a_worker_without_a_binary_for_its_platform_gets_an_error_row_naming_it(tools):
    run = spec.load(HERE.parent / "examples" / "small.toml").runs[0]
    elsewhere = {"riscv64-linux": task.Artifact("rehab-cosim", tools["cosim"])}
    row = task.run_one(
        run,
        task.Tools(
            elsewhere,
            task.Artifact("RehabController.fmu", tools["controller"]),
            task.Artifact("Leg2Dof.fmu", tools["leg"]),
        ),
    )
    assert row["status"] == "error"
    assert f"this worker is {task.platform_tuple()}" in row["error"]
    assert "riscv64-linux" in row["error"] and "--cosim-for" in row["error"]


def test_a_worker_runs_the_binary_for_its_own_platform(tools):
    run = spec.load(HERE.parent / "examples" / "small.toml").runs[0]
    binaries = {
        task.platform_tuple(): task.Artifact("rehab-cosim", tools["cosim"]),
        "aarch64-linux": task.Artifact("rehab-cosim", "/nonexistent/rehab-cosim"),
    }
    row = task.run_one(
        run,
        task.Tools(
            binaries,
            task.Artifact("RehabController.fmu", tools["controller"]),
            task.Artifact("Leg2Dof.fmu", tools["leg"]),
        ),
    )
    assert row["status"] == "ok", row["error"]
