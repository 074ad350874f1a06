"""The loop the FMUs run in: a [loop] table (communication step, sensor delay in seconds,
coupling; each fixed, a grid or drawn), its validation, its part in each run's key and row,
the envelope `rehab-sweep success` prints (sensor delay x step), and a short real sweep of it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from rehab_sweep import report, runner, spec, success, table, task

LOOPS = """
name = "loops"
seed = 4
stop = { paper = 280.0, weak = 120.0, strong = 120.0 }

[leg]
size = 2
scenario = ["weak", "paper"]
m1 = { dist = "uniform", low = 6.0, high = 10.0 }

[loop]
step = [0.001, 0.01, 0.02]
delay = [0.0, 0.005, 0.01, 0.02]
coupling = "jacobi"
"""


# --- the description --------------------------------------------------------------------------


def test_the_loop_is_crossed_with_the_legs_and_counted_in_whole_steps():
    s = spec.parse(LOOPS)
    # 3 steps x 4 delays, of which at 10 ms: 5 ms and 10 ms are both one step; at 20 ms:
    # 0 and 5 ms are both none, 10 and 20 ms both one step -> 12 - 3 = 9 loops
    assert s.loop_merged == 3
    assert len(s.runs) == s.total == 2 * 2 * 9
    assert s.loop_axes == {"step": [0.001, 0.01, 0.02], "delay": [0.0, 0.005, 0.01, 0.02]}
    assert s.loop_names == ["step", "delay", "coupling"]
    loops = {(r.step, r.leg["delay_steps"], r.loop["delay"]) for r in s.runs}
    assert loops == {
        (0.001, 0, 0.0),
        (0.001, 5, 0.005),
        (0.001, 10, 0.01),
        (0.001, 20, 0.02),
        (0.01, 0, 0.0),
        (0.01, 1, 0.01),
        (0.01, 2, 0.02),
        (0.02, 0, 0.0),
        (0.02, 1, 0.02),
    }
    for r in s.runs:
        assert r.loop["step"] == r.step and r.coupling == "jacobi"
        assert type(r.leg["delay_steps"]) is int
    # each leg draw in every loop, with the same parameters
    for leg_id in (0, 1):
        mine = [r for r in s.runs if r.leg_id == leg_id]
        assert len(mine) == 18 and len({r.leg["m1"] for r in mine}) == 1
    assert len({r.key for r in s.runs}) == 36


def test_halves_round_up_and_floating_point_does_not_move_them():
    assert spec.delay_steps(0.005, 0.01) == 1  # a half
    assert spec.delay_steps(0.015, 0.002) == 8  # 7.5
    assert spec.delay_steps(0.015, 0.001) == 15  # 14.999999999999998 in floating point
    assert spec.delay_steps(0.0049, 0.01) == 0
    assert spec.delay_steps(0.0, 0.02) == 0


def test_the_loop_is_part_of_the_key_and_adds_nothing_without_it():
    base = spec.parse(LOOPS)
    key = {(r.leg_id, r.leg["scenario"], r.step, r.leg["delay_steps"]): r.key for r in base.runs}
    gs = spec.parse(LOOPS.replace('coupling = "jacobi"', 'coupling = "gauss-seidel"'))
    other = {(r.leg_id, r.leg["scenario"], r.step, r.leg["delay_steps"]): r.key for r in gs.runs}
    assert key.keys() == other.keys()
    assert not set(key.values()) & set(other.values())
    # a step or a delay more keeps the runs both have
    wider = spec.parse(LOOPS.replace("delay = [0.0, ", "delay = [0.0, 0.015, "))
    assert {r.key for r in base.runs} < {r.key for r in wider.runs}
    # no [loop]: the keys of before (the top-level step is the run's step, as it was)
    plain = "stop = 30.0\nstep = 0.002\n[leg]\nscenario = 'weak'\n"
    r = spec.parse(plain).runs[0]
    assert r.loop == {} and "loop" not in r.identity() and r.step == 0.002
    assert r.key == spec.run_key(
        {
            "patient": {},
            "controller": {},
            "leg": {"scenario": "weak"},
            "stop": 30.0,
            "step": 0.002,
            "scenario": {},
        }
    )
    # a [loop] that only sets the coupling keeps the controller's default step
    only = spec.parse("stop = 30.0\n[leg]\nscenario = 'weak'\n[loop]\ncoupling = 'jacobi'\n")
    assert only.runs[0].step is None and only.runs[0].loop == {"coupling": "jacobi"}
    assert "delay_steps" not in only.runs[0].leg


def test_loop_draws_are_seeded_per_setting():
    text = """
stop = 30.0
[leg]
scenario = "weak"
[loop]
size = 50
step = 0.002
delay = { dist = "uniform", low = 0.0, high = 0.02 }
coupling = { dist = "choice", values = ["gauss-seidel", "jacobi"] }
"""
    a, b = spec.parse(text), spec.parse(text)
    assert [r.loop for r in a.runs] == [r.loop for r in b.runs]
    assert {r.coupling for r in a.runs} == {"gauss-seidel", "jacobi"}
    assert all(0 <= r.leg["delay_steps"] <= 10 for r in a.runs)
    assert all(r.loop["delay"] == round(r.leg["delay_steps"] * 0.002, 12) for r in a.runs)
    # 50 draws, merged where the whole steps and the coupling come out the same
    assert len(a.runs) + a.loop_merged == 50 and len(a.runs) <= 22
    # the delay's draws do not depend on the coupling's
    choice = '{ dist = "choice", values = ["gauss-seidel", "jacobi"] }'
    fixed = spec.parse(text.replace(choice, '"jacobi"'))
    assert {r.leg["delay_steps"] for r in fixed.runs} == {r.leg["delay_steps"] for r in a.runs}


@pytest.mark.parametrize(
    "text, message",
    [
        ("[loop]\nstep = 0.01\nwait = 1\n", "[loop]: unknown key(s) wait"),
        ("step = 0.01\n[loop]\nstep = 0.02\n", "step is given twice"),
        ("[loop]\ndelay = 0.01\n", "loop.delay needs the communication step"),
        ("[loop]\nstep = 0.001\ndelay = 0.01\n[leg]\ndelay_steps = 2\n", "given twice"),
        ("[loop]\ncoupling = 'parallel'\n", "'parallel' is not a coupling"),
        ("[loop]\ncoupling = ['jacobi', 'gauss']\n", "'gauss' is not a coupling"),
        ("[loop]\nstep = 0.001\ndelay = -0.001\n", "loop.delay: the sensor delay must be"),
        ("[loop]\nstep = [0.001, 0.0]\n", "loop.step: the communication step must be"),
        ("[loop]\nstep = 'fast'\n", "loop.step: expected a number"),
        ("[loop]\nstep = 0.001\ndelay = 2.0\n", "2000 steps of 0.001 s"),
        ("[loop]\nstep = { dist = 'uniform', low = 0.001, high = 0.02 }\n", "size is needed"),
        ("[loop]\nsize = 3\nstep = 0.001\n", "no loop setting has a distribution"),
        (
            "[loop]\nsize = 3\nstep = { dist = 'uniform', low = -0.01, high = 0.0 }\n",
            "the communication step must be",
        ),
        ("[loop]\nstep = { grid = 0.01 }\n", "grid must be a list"),
        ("loop = 3\n", "loop must be a table"),
    ],
)
def test_bad_loops_say_what_is_wrong(text, message):
    with pytest.raises(spec.SpecError) as e:
        spec.parse("stop = 30.0\n" + text, "bad.toml")
    assert message in str(e.value), str(e.value)


def test_a_run_of_a_loop_sets_its_step_coupling_and_delay():
    run = next(r for r in spec.parse(LOOPS).runs if r.step == 0.01 and r.leg["delay_steps"])
    cmd = task.command(run, "cosim", "C.fmu", "L.fmu", None)
    assert cmd[cmd.index("--step") + 1] == "0.01"
    assert cmd[cmd.index("--coupling") + 1] == "jacobi"
    sets = [cmd[i + 1] for i, a in enumerate(cmd) if a == "--set"]
    assert f"leg.delay_steps={run.leg['delay_steps']}" in sets
    row = task.base_row(run)
    assert row["loop.step"] == 0.01 and row["loop.coupling"] == "jacobi"
    assert row["loop.delay"] == 0.01 * run.leg["delay_steps"] and row["step"] == 0.01
    cols = task.columns(["a"], ["delay_steps", "m1"], ["step", "delay", "coupling"])
    at = cols.index
    assert at("leg.m1") < at("loop.step") < at("loop.delay") < at("loop.coupling") < at("stop")
    # without a coupling, rehab-cosim's default
    plain = spec.parse("stop = 3.0\n[leg]\nscenario = 'weak'\n").runs[0]
    assert "--coupling" not in task.command(plain, "cosim", "C.fmu", "L.fmu", None)


# --- the envelope -----------------------------------------------------------------------------

WEAK = {
    "status": "ok",
    "leg.scenario": "weak",
    "stop": "120.0",
    "safety_stop_count": "0",
    "first_stop_t": "",
    "safety_stop_s": "4.436",
    "initial_stop_s": "4.436",
    "rms_e_last_cycle": "0.0003",
    "max_abs_dq": "0.3",
}


def _loop_table(path):
    """Weak and strong runs of 2 legs in loops whose successes are known: every run at a 20 ms
    step with a sensor delay fails (the strong one by a stop, the weak one by overspeed), and
    Gauss-Seidel at 1 ms with 15 ms of delay fails for leg 1's weak run."""
    rows = []
    for coupling in ("gauss-seidel", "jacobi"):
        for step, steps in ((0.001, (0, 5, 15)), (0.02, (0, 1))):
            for n in steps:
                for leg_id in (0, 1):
                    for p in ("weak", "strong"):
                        r = {**WEAK, "leg.scenario": p, "leg_id": leg_id, "step": step}
                        r.update({"leg.delay_steps": n, "loop.coupling": coupling})
                        r["key"] = f"{coupling}-{step}-{n}-{leg_id}-{p}"
                        if step == 0.02 and n:
                            if p == "strong":
                                r.update(safety_stop_count="1", first_stop_t="7.3")
                            else:
                                r["max_abs_dq"] = "3.2"
                        if (coupling, step, n, leg_id, p) == ("gauss-seidel", 0.001, 15, 1, "weak"):
                            r["rms_e_last_cycle"] = "0.05"
                        rows.append(r)
    with table.Table(path, list(rows[0])) as t:
        for r in rows:
            t.append(r)
    return table.read(path)[1]


def test_speed_beyond_dq_max_is_not_a_success():
    assert success.judge({**WEAK, "max_abs_dq": "3.2"}).kind == "faster than dq_max"
    assert success.judge({**WEAK, "max_abs_dq": "3.0"}).ok is True
    assert success.judge({**WEAK, "max_abs_dq": "nan"}).kind == "faster than dq_max"
    # a dq_max the sweep set is the limit
    assert success.judge({**WEAK, "max_abs_dq": "3.2", "controller.dq_max": "4.0"}).ok is True
    # a table from before the summary had it: no such check
    assert success.judge({**WEAK, "max_abs_dq": ""}).ok is True
    # a summary's null (a reading that was not finite) reaches the row as NaN
    row = task.summary_row(
        spec.parse("stop = 3.0\n[leg]\nscenario = 'weak'\n").runs[0],
        {"max_abs_dq": None, "mode_share": dict.fromkeys(task.SHARE_FIELDS, 0.25)},
    )
    assert success.judge({**WEAK, "max_abs_dq": table._cell(row["max_abs_dq"])}).ok is False


def test_the_envelope_counts_each_cell_of_delay_and_step(tmp_path):
    rows = _loop_table(tmp_path / "runs.csv")
    env = report.envelope(rows)
    assert list(env) == ["gauss-seidel", "jacobi"]
    delays, steps, cells = env["gauss-seidel"]
    # the delay the leg applied, in ms: delay_steps x step
    assert delays == ["0", "5", "15", "20"] and steps == ["1", "20"]
    assert cells[("0", "1")] == {"weak": (2, 2), "strong": (2, 2), "all": (4, 4)}
    assert cells[("15", "1")] == {"weak": (1, 2), "strong": (2, 2), "all": (3, 4)}
    assert cells[("20", "20")] == {"weak": (0, 2), "strong": (0, 2), "all": (0, 4)}
    assert ("5", "20") not in cells
    assert env["jacobi"][2][("15", "1")]["all"] == (4, 4)
    md = report.success_markdown(rows)
    assert "Envelope, gauss-seidel coupling, all patients" in md
    assert "Envelope, jacobi coupling, `weak`" in md
    at = md.index("Envelope, gauss-seidel coupling, all patients")
    block = md[at:].split("\n\n")[1]
    assert block.splitlines() == [
        "| delay (ms) \\ step (ms) | 1 | 20 |",
        "| --- | --- | --- |",
        "| 0 | 4/4 | 4/4 |",
        "| 5 | 4/4 | – |",
        "| 15 | 3/4 | – |",
        "| 20 | – | 0/4 |",
    ]
    assert "| weak | faster than dq_max | 4 |" in md
    # a table of one loop has no envelope
    one = [r for r in rows if r["step"] == "0.001" and r["leg.delay_steps"] == "0"]
    one = [r for r in one if r["loop.coupling"] == "jacobi"]
    assert "Envelope" not in report.success_markdown(one)


def test_many_delays_are_binned(tmp_path):
    rows = []
    for n in range(20):
        r = {**WEAK, "key": str(n), "leg_id": n, "step": "0.001", "leg.delay_steps": str(n)}
        rows.append(r)
    delays, steps, cells = report.envelope(rows)["gauss-seidel"]
    assert steps == ["1"] and len(delays) <= 6 and delays[0].startswith("[0")
    assert sum(c["all"][1] for c in cells.values()) == 20


# --- for real ---------------------------------------------------------------------------------

SHORT = """
name = "short-loops"
seed = 3
stop = 6.0

[leg]
scenario = "weak"
m1 = 9.6
m2 = 9.6

[loop]
step = [0.005, 0.02]
delay = [0.0, 0.01]
coupling = ["gauss-seidel", "jacobi"]
"""


def test_a_short_sweep_of_loops_equals_the_runs_one_by_one(tools, client, tmp_path):
    sweep = spec.parse(SHORT, "short.toml")
    assert len(sweep.runs) == 8 and sweep.loop_merged == 0
    out = runner.run_sweep(
        sweep,
        tmp_path / "runs.csv",
        client=client,
        progress=False,
        **{k: tools[k] for k in ("cosim", "controller", "leg")},
    )
    assert out.complete and out.failed == 0, [r["error"] for r in out.rows.values()]
    header, rows = table.read(tmp_path / "runs.csv")
    assert {"loop.step", "loop.delay", "loop.coupling", "max_abs_dq", "coupling"} <= set(header)
    for r in rows:
        # the row's columns alone say what ran
        cmd = [tools["cosim"], "--controller", tools["controller"], "--leg", tools["leg"]]
        cmd += ["--stop", r["stop"], "--step", r["loop.step"], "--coupling", r["loop.coupling"]]
        for col, v in r.items():
            if col.startswith("leg.") and v != "":
                cmd += ["--set", f"{col}={v}"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        s = json.loads(done.stdout)
        assert s["coupling"] == r["coupling"] == r["loop.coupling"]
        assert s["step"] == float(r["step"])
        assert json.loads(r["rms_e_per_cycle"]) == s["rms_e_per_cycle"]
        assert float(r["max_abs_dq"]) == s["max_abs_dq"]
        assert float(r["initial_stop_s"]) == s["initial_stop_s"]
        assert float(r["loop.delay"]) == int(r["leg.delay_steps"]) * float(r["step"])
    # every loop its own run: Jacobi differs from Gauss-Seidel, a delay from none
    assert len({r["rms_e_per_cycle"] for r in rows}) == 8
    done = subprocess.run(
        [sys.executable, "-m", "rehab_sweep", "success", str(tmp_path / "runs.csv")],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    # (6 s: the weak patient's first cycle is not over, so none is a success)
    assert "| delay (ms) \\ step (ms) | 5 | 20 |" in done.stdout
    assert "| 10 | 0/1 | – |" in done.stdout and "| 20 | – | 0/1 |" in done.stdout
