"""A sweep over the controller's desired trajectory: `[controller] trajectory = [...]` is a
grid axis like any other (the String parameter goes to rehab-cosim as `--set
controller.trajectory=NAME`, "" for Eq 56), and each run follows its table from the FMU's
resources."""

from __future__ import annotations

from pathlib import Path

from rehab_sweep import spec, task

TABLES = ["", "gait.csv", "knee_flexion.csv"]

SWEEP = """
name = "trajectories"
seed = 1
stop = 12.0

[leg]
scenario = "weak"

[controller]
trajectory = ["", "gait.csv", "knee_flexion.csv"]
"""


def test_a_trajectory_axis_is_one_run_per_table():
    s = spec.parse(SWEEP, "trajectories.toml")
    assert len(s.runs) == 3
    assert s.controller_axes == {"trajectory": TABLES}
    assert [r.controller["trajectory"] for r in s.runs] == TABLES
    assert len({r.key for r in s.runs}) == 3
    for r, name in zip(s.runs, TABLES):
        cmd = task.command(r, "rehab-cosim", "c.fmu", "l.fmu", None)
        at = cmd.index(f"controller.trajectory={name}")
        assert cmd[at - 1] == "--set"


def test_each_run_follows_its_table(tools):
    s = spec.parse(SWEEP, "trajectories.toml")
    cosim, controller, leg = (
        task.Artifact(Path(tools[k]).name, tools[k]) for k in ("cosim", "controller", "leg")
    )
    shipped = task.Tools({task.platform_tuple(): cosim}, controller, leg)
    rows = [task.run_one(r, shipped) for r in s.runs]
    for row in rows:
        assert row["status"] == "ok", row["error"]
        assert int(row["safety_stop_count"]) == 0
    # where each path first comes within a of q0 (Eq 8): Eq 56 at 4.436 s, gait.csv at
    # 1.004 s, knee_flexion.csv at 1.438 s
    exits = [round(float(r["initial_stop_s"]), 3) for r in rows]
    assert exits == [4.436, 1.004, 1.438], exits
    assert [r["controller.trajectory"] for r in rows] == TABLES
