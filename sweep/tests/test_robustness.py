"""Mismatched legs: leg parameters drawn from distributions, a built-in patient per run (a grid
axis over the leg's `scenario`) with a stop per patient, the success rule of each patient, the
success-per-parameter report, and a short real sweep of them."""

from __future__ import annotations

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import pytest

from rehab_sweep import report, runner, spec, success, table, task

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

LEGS = """
name = "legs"
seed = 5
stop = { paper = 280.0, weak = 120.0, strong = 120.0 }

[leg]
size = 6
scenario = ["weak", "strong", "paper"]
m1 = { dist = "uniform", low = 6.0, high = 10.0 }
lc2 = { dist = "normal", mean = 0.4, sd = 0.03, min = 0.34, max = 0.46 }
b1 = [0.0, 0.5]
k1 = 2.0
delay_steps = { dist = "integer", low = 0, high = 3 }
noise_seed = { dist = "choice", values = [1, 2, 3] }
"""


# --- the description --------------------------------------------------------------------------


def test_legs_are_draws_x_grid_x_patients_with_a_stop_per_patient():
    s = spec.parse(LEGS)
    # 6 draws x 2 values of b1 x 3 patients
    assert len(s.runs) == s.total == 36
    assert s.leg_drawn == ["m1", "lc2", "delay_steps", "noise_seed"]
    assert s.leg_axes == {"scenario": ["weak", "strong", "paper"], "b1": [0.0, 0.5]}
    assert sorted({r.leg_id for r in s.runs}) == list(range(6))
    for r in s.runs:
        assert r.patient == {} and r.scenario == {} and r.patient_id == 0
        assert r.builtin_scenario == r.leg["scenario"]
        assert r.stop == (280.0 if r.leg["scenario"] == "paper" else 120.0)
        assert 6.0 <= r.leg["m1"] <= 10.0 and 0.34 <= r.leg["lc2"] <= 0.46
        assert r.leg["k1"] == 2.0
        # integer draws stay integers (rehab-cosim reads an Integer parameter's text)
        assert type(r.leg["delay_steps"]) is int and 0 <= r.leg["delay_steps"] <= 3
        assert r.leg["noise_seed"] in (1, 2, 3) and type(r.leg["noise_seed"]) is int
    # one leg draw: the same parameters with each patient and each b1
    for leg_id in range(6):
        mine = [r for r in s.runs if r.leg_id == leg_id]
        assert len(mine) == 6
        assert len({(r.leg["m1"], r.leg["lc2"], r.leg["delay_steps"]) for r in mine}) == 1
        assert {(r.leg["scenario"], r.leg["b1"]) for r in mine} == {
            (p, b) for p in ("weak", "strong", "paper") for b in (0.0, 0.5)
        }
    assert len({r.key for r in s.runs}) == 36


def test_leg_draws_are_reproducible_from_the_seed_and_per_parameter():
    a, b = spec.parse(LEGS), spec.parse(LEGS)
    assert [r.leg for r in a.runs] == [r.leg for r in b.runs]
    assert [r.key for r in a.runs] == [r.key for r in b.runs]
    other = spec.parse(LEGS.replace("seed = 5", "seed = 6"))
    assert {r.leg["m1"] for r in other.runs}.isdisjoint({r.leg["m1"] for r in a.runs})

    def m1s(sweep):
        return [r.leg["m1"] for r in sweep.runs if r.leg["scenario"] == "weak" and r.leg["b1"]]

    # A parameter's draws depend on the seed and its name only: not on the others, nor on
    # the table's order, nor on the grids.
    fewer = spec.parse(LEGS.replace('lc2 = { dist = "normal"', 'lc2x = 0.4\n# { dist = "normal"'))
    assert m1s(fewer) == m1s(a)
    lines = LEGS.splitlines()
    at = lines.index("[leg]")
    reordered = "\n".join(lines[: at + 1] + list(reversed(lines[at + 1 :])))
    assert m1s(spec.parse(reordered)) == m1s(a)
    no_grid = spec.parse(LEGS.replace("b1 = [0.0, 0.5]", "b1 = 0.5"))
    assert m1s(no_grid) == m1s(a)
    # More draws keep the first ones.
    more = spec.parse(LEGS.replace("size = 6", "size = 9"))
    assert m1s(more)[:6] == m1s(a)
    # Over many draws the integers cover their range, both ends included.
    many = spec.parse(LEGS.replace("size = 6", "size = 200"))
    assert {r.leg["delay_steps"] for r in many.runs} == {0, 1, 2, 3}


def test_a_scenario_grid_without_draws_and_a_stop_default():
    s = spec.parse(
        'stop = { paper = 280.0, default = 60.0 }\n[leg]\nscenario = ["weak", "passive", "paper"]\n'
    )
    assert [(r.leg["scenario"], r.stop, r.leg_id) for r in s.runs] == [
        ("weak", 60.0, 0),
        ("passive", 60.0, 0),
        ("paper", 280.0, 0),
    ]
    one = spec.parse('stop = 30.0\n[leg]\nscenario = "strong"\nm1 = 9.0\n')
    assert [(r.leg, r.stop) for r in one.runs] == [({"scenario": "strong", "m1": 9.0}, 30.0)]


def test_a_built_in_patient_runs_without_a_scenario_file():
    run = spec.parse(LEGS).runs[0]
    cmd = task.command(run, "cosim", "C.fmu", "L.fmu", None)
    sets = [cmd[i + 1] for i, a in enumerate(cmd) if a == "--set"]
    assert sets.count(f"leg.scenario={run.leg['scenario']}") == 1
    assert not any(x.startswith("leg.scenario=") and x.endswith(".toml") for x in sets)
    assert f"leg.delay_steps={run.leg['delay_steps']}" in sets  # an integer's text: "2", not "2.0"
    assert cmd[cmd.index("--stop") + 1] == "120.0"
    # A generated patient still gets its file.
    old = spec.parse((EXAMPLES / "small.toml").read_text()).runs[0]
    assert task.command(old, "c", "C", "L", "/tmp/p.toml")[-1] == "leg.scenario=/tmp/p.toml"
    row = task.base_row(run)
    assert row["leg_id"] == run.leg_id and row["leg.scenario"] == run.leg["scenario"]


def _digest(keys):
    return hashlib.sha256(",".join(keys).encode()).hexdigest()[:16]


def test_keys_of_existing_descriptions_are_unchanged():
    # Computed with the sweep before legs could be drawn (commit 5a70edc): a re-run of an
    # existing sweep still finds every run it has.
    text = (EXAMPLES / "small.toml").read_text()
    s = spec.parse(text)
    keys = [r.key for r in s.runs]
    assert keys[0] == "7fd93a85b287f2c2" and keys[-1] == "359d709e33118a2c"
    assert _digest(keys) == "f0702b6ba6553223"
    assert [r.index for r in s.runs] == list(range(48))
    assert {r.leg_id for r in s.runs} == {0}
    # ... a leg grid included
    grid = spec.parse(text + "\n[leg]\nb1 = [0.0, 0.5]\nm1 = 9.0\n")
    assert len(grid.runs) == 96
    assert _digest([r.key for r in grid.runs]) == "bdcafd595a751711"


@pytest.mark.parametrize(
    "text, message",
    [
        (
            "stop = 1.0\n[leg]\nm1 = { dist = 'uniform', low = 6.0, high = 10.0 }\n",
            "size is needed",
        ),
        ("stop = 1.0\n[leg]\nsize = 3\nm1 = 8.0\n", "no leg parameter has a distribution"),
        ("stop = 1.0\n[leg]\nsize = 0\nm1 = { dist = 'uniform', low = 6, high = 10 }\n", ">= 1"),
        ("stop = 1.0\n[leg]\nsize = 2\nd = { dist = 'integer', low = 0.0, high = 3 }\n", "integer"),
        (
            "stop = 1.0\n[leg]\nsize = 2\nd = { dist = 'integer', low = 3, high = 0 }\n",
            "low <= high",
        ),
        ("stop = 1.0\n[leg]\nscenario = 'brave'\n", "'brave' is not a built-in scenario"),
        ("stop = 1.0\n[leg]\nscenario = ['weak', 'x.toml']\n", "not a built-in scenario"),
        ("stop = 1.0\n[leg]\nscenario = 'weak'\n[population]\nk_h = 1.0\n", "cannot be combined"),
        ("stop = 1.0\n[leg]\nscenario = 'weak'\n[scenario]\nperiod = 5.0\n", "cannot be combined"),
        ("stop = { weak = 1.0 }\n", "needs leg.scenario"),
        ("stop = { weak = 1.0 }\n[leg]\nscenario = ['weak', 'paper']\n", "no stop for scenario"),
        ("stop = { weak = -1.0 }\n[leg]\nscenario = 'weak'\n", "stop.weak must be"),
        ("stop = { brave = 1.0 }\n[leg]\nscenario = 'weak'\n", "unknown scenario(s) brave"),
        (
            "stop = 1.0\n[leg]\nsize = 2\nscenario = { dist = 'uniform', low = 0, high = 1 }\n",
            "choice",
        ),
    ],
)
def test_bad_leg_descriptions_say_what_is_wrong(text, message):
    with pytest.raises(spec.SpecError) as e:
        spec.parse(text, "bad.toml")
    assert message in str(e.value), str(e.value)


def test_the_robustness_example_expands():
    s = spec.load(EXAMPLES / "robustness.toml")
    # 30 legs x 3 patients x 40 loops (5 steps x 5 delays x 2 couplings, 10 of them the same
    # as another in whole steps)
    assert s.name == "robustness" and len(s.runs) == 3600 and s.loop_merged == 10
    by = {p: [r for r in s.runs if r.leg["scenario"] == p] for p in ("weak", "strong", "paper")}
    assert {p: len(v) for p, v in by.items()} == {"weak": 1200, "strong": 1200, "paper": 1200}
    assert {r.stop for r in by["paper"]} == {280.0}
    assert {r.stop for r in by["weak"] + by["strong"]} == {120.0}
    assert {r.step for r in s.runs} == {0.001, 0.002, 0.005, 0.01, 0.02}
    assert {r.coupling for r in s.runs} == {"gauss-seidel", "jacobi"}
    assert {(r.step, r.leg["delay_steps"]) for r in s.runs if r.step == 0.02} == {
        (0.02, 0),
        (0.02, 1),
    }
    assert {r.leg["delay_steps"] for r in s.runs if r.step == 0.001} == {0, 5, 10, 15, 20}
    # each leg in every loop, with the same parameters
    for leg_id in (0, 29):
        mine = [r for r in by["paper"] if r.leg_id == leg_id]
        assert len(mine) == 40
        assert len({r.leg["m1"] for r in mine}) == 1
    one_loop = {"step": 0.001, "delay": 0.0, "coupling": "gauss-seidel"}
    legs = [r.leg for r in by["paper"] if r.loop == one_loop]
    assert len(legs) == 30
    assert all(6.0 <= leg["m1"] <= 10.0 and 6.0 <= leg["m2"] <= 10.0 for leg in legs)
    assert all(0.45 <= leg["l1"] <= 0.55 and 0.54 <= leg["l2"] <= 0.66 for leg in legs)
    assert all(0.255 <= leg["lc1"] <= 0.345 and 0.34 <= leg["lc2"] <= 0.46 for leg in legs)
    for name, hi in (("I1c", 0.1), ("b1", 0.5), ("fc2", 0.5), ("k1", 5.0), ("noise_q", 1e-4)):
        assert all(0.0 <= leg[name] <= hi for leg in legs), name
    assert all(0.0 <= leg["noise_dq"] <= 2e-3 for leg in legs)
    assert len({leg["noise_seed"] for leg in legs}) == 30


# --- the success rule -------------------------------------------------------------------------

# A paper run of the nominal leg, as its table row reads (strings, from the CSV).
PAPER = {
    "status": "ok",
    "leg.scenario": "paper",
    "stop": "280.0",
    "step": "",
    "safety_stop_count": "1",
    "first_stop_t": "273.318",
    "safety_stop_s": "11.118",
    "initial_stop_s": "4.436",
    "rms_e_last_cycle": "0.6181",
}
WEAK = {
    "status": "ok",
    "leg.scenario": "weak",
    "stop": "120.0",
    "safety_stop_count": "0",
    "first_stop_t": "",
    "safety_stop_s": "4.436",
    "initial_stop_s": "4.436",
    "rms_e_last_cycle": "0.0003",
    "rms_e_per_cycle": "[0.276, 0.0003]",
}
STRONG = {**WEAK, "leg.scenario": "strong", "rms_e_last_cycle": "0.0431"}


@pytest.mark.parametrize(
    "row, ok, kind",
    [
        (WEAK, True, "success"),
        ({**WEAK, "rms_e_last_cycle": "0.0201"}, False, "last-cycle RMS |e| > 0.02 rad"),
        ({**WEAK, "rms_e_last_cycle": "0.02"}, True, "success"),
        # the last cycle read from the per-cycle list when the column is empty
        ({**WEAK, "rms_e_last_cycle": "", "rms_e_per_cycle": "[0.2, 0.03]"}, False, "last-cycle"),
        ({**WEAK, "safety_stop_count": "1", "first_stop_t": "50.0"}, False, "safety-stop"),
        ({**WEAK, "initial_stop_s": "4.5"}, False, "initial stop exit not 4.435 +- 0.05 s"),
        ({**WEAK, "initial_stop_s": "4.385"}, True, "success"),
        ({**WEAK, "initial_stop_s": "0.0"}, False, "initial stop exit"),
        (STRONG, True, "success"),  # a larger error, but no stop
        ({**STRONG, "safety_stop_count": "2", "first_stop_t": "4.44"}, False, "safety-stop"),
        ({**STRONG, "max_e_after_initial_stop": "0.25"}, True, "success"),
        ({**STRONG, "max_e_after_initial_stop": "0.27"}, False, "max |e| >= a"),
        ({**STRONG, "max_e_after_initial_stop": "0.25", "controller.a": "0.2"}, False, "max |e|"),
        (PAPER, True, "success"),
        ({**PAPER, "safety_stop_count": "0", "first_stop_t": ""}, False, "no safety-stop after"),
        ({**PAPER, "first_stop_t": "150.0"}, False, "safety-stop before 271 s"),
        # entered at 273.3 s but left it: less time in it than the run had left
        ({**PAPER, "safety_stop_s": "10.5"}, False, "left the push's safety-stop"),
        # released as the push fades out (after 279.7 s): held while the push lasted
        ({**PAPER, "safety_stop_s": "10.9"}, True, "success"),
        ({**PAPER, "safety_stop_s": "10.7"}, False, "left the push's safety-stop"),
        ({**PAPER, "safety_stop_count": "2"}, False, "left the push's safety-stop"),
        ({**PAPER, "stop": "120.0"}, False, "run shorter than 271 s"),
        ({**PAPER, "initial_stop_s": "4.3", "safety_stop_s": "10.982"}, False, "initial stop"),
        ({**PAPER, "status": "error", "error": "exit 1: diverged"}, False, "run failed"),
        ({**WEAK, "leg.scenario": "passive"}, None, "no rule for passive"),
        ({**WEAK, "leg.scenario": ""}, None, "no rule for a generated patient"),
    ],
)
def test_success_of_hand_made_rows(row, ok, kind):
    v = success.judge(row)
    assert v.ok is ok, v
    assert v.kind.startswith(kind), v
    assert success.success(row) is ok


def test_success_of_numbers_as_the_task_gives_them():
    # A row straight from task.summary_row: numbers, None for a missing first stop.
    row = {**WEAK, "safety_stop_count": 0, "first_stop_t": None, "initial_stop_s": 4.435}
    row["rms_e_last_cycle"] = 0.001
    assert success.judge(row).ok is True


# --- the report -------------------------------------------------------------------------------


def _hand_made_table(path: Path) -> list[dict]:
    """A table of 3 patients x 8 legs whose successes are known: paper fails for legs 5, 7."""
    rows = []
    for leg_id in range(8):
        m1 = 6.0 + 0.5 * leg_id
        for p, base in (("weak", WEAK), ("strong", STRONG), ("paper", PAPER)):
            r = {**base, "key": f"{leg_id}-{p}", "leg_id": leg_id, "leg.scenario": p}
            r.update({"leg.m1": m1, "leg.delay_steps": leg_id % 2, "leg.noise_seed": leg_id})
            r.update({"leg.k1": 2.0, "peak_tau": 90.0, "rms_e": 0.05, "stopped": 0})
            r.update({f"share_{m}": 0.25 for m in task.SHARE_FIELDS})
            if p == "paper" and leg_id in (5, 7):
                r["first_stop_t"] = "200.0"
            rows.append(r)
    cols = ["key", "leg_id", "leg.delay_steps", "leg.k1", "leg.m1", "leg.noise_seed"]
    cols += ["leg.scenario", *sorted({k for r in rows for k in r} - set(cols))]
    with table.Table(path, cols) as t:
        for r in rows:
            t.append(r)
    return table.read(path)[1]


def test_success_per_parameter_is_written_and_deterministic(tmp_path):
    rows = _hand_made_table(tmp_path / "runs.csv")
    assert report.success_fractions(rows) == {
        "weak": (8, 8),
        "strong": (8, 8),
        "paper": (6, 8),
        "all": (22, 24),
    }
    # The varied leg parameters: not the fixed k1, nor the patient, nor the noise's seed.
    assert report.varied_leg_parameters(rows) == ["leg.m1", "leg.delay_steps"]
    bins = report.success_by_bin(rows, "leg.delay_steps")
    assert [b[2] for b, _ in bins] == ["0", "1"]
    assert bins[1][1]["paper"] == (2, 4) and bins[0][1]["paper"] == (4, 4)
    assert bins[0][1]["all"] == (12, 12)
    m1 = report.success_by_bin(rows, "leg.m1")
    assert sum(c["all"][1] for _, c in m1) == 24  # every row in one bin
    assert m1[-1][0][2].endswith("]") and sum(c["paper"][0] for _, c in m1) == 6

    written = report.write(tmp_path / "runs.csv")
    png = tmp_path / "success_by_parameter.png"
    assert png in written
    data = png.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
    report.write(tmp_path / "runs.csv", tmp_path / "again")
    assert (tmp_path / "again" / "success_by_parameter.png").read_bytes() == data

    md = report.success_markdown(rows)
    assert "| paper | 8 | 8 | 6/8 (75 %) |" in md
    assert "| **overall** | 8 | 24 | 22/24 (92 %) |" in md
    assert "| delay_steps [steps] | 1 | paper | 2/4 (50 %) |" in md
    assert "| paper | safety-stop before 271 s | 2 |" in md


def test_no_success_figure_for_generated_patients(tmp_path):
    rows = _hand_made_table(tmp_path / "runs.csv")
    for r in rows:
        r["leg.scenario"] = ""
    with table.Table(tmp_path / "gen" / "runs.csv", list(rows[0])) as t:
        for r in rows:
            t.append(r)
    names = [p.name for p in report.write(tmp_path / "gen" / "runs.csv")]
    assert "success_by_parameter.png" not in names and len(names) == 4
    with pytest.raises(ValueError, match="no row has a success rule"):
        report.success_markdown(rows)


# --- for real ---------------------------------------------------------------------------------

SHORT = """
name = "short-legs"
seed = 9
stop = { weak = 6.0, strong = 6.0, paper = 6.0 }

[leg]
size = 3
scenario = ["weak", "strong", "paper"]
m1 = { dist = "uniform", low = 6.0, high = 10.0 }
k2 = { dist = "uniform", low = 0.0, high = 5.0 }
noise_q = { dist = "uniform", low = 0.0, high = 1e-4 }
noise_seed = { dist = "integer", low = 1, high = 1000 }
delay_steps = { dist = "integer", low = 0, high = 3 }
"""


def test_a_short_sweep_of_mismatched_legs_equals_the_runs_one_by_one(tools, client, tmp_path):
    sweep = spec.parse(SHORT, "short.toml")
    assert len(sweep.runs) == 9
    out = runner.run_sweep(
        sweep,
        tmp_path / "runs.csv",
        client=client,
        progress=False,
        **{k: tools[k] for k in ("cosim", "controller", "leg")},
    )
    assert out.complete and out.failed == 0, [r["error"] for r in out.rows.values()]
    _, rows = table.read(tmp_path / "runs.csv")
    assert [r["key"] for r in rows] == [r.key for r in sweep.runs]
    for r in rows:
        # the row's columns alone say what ran: the leg's parameters, its built-in patient
        cmd = [tools["cosim"], "--controller", tools["controller"], "--leg", tools["leg"]]
        cmd += ["--stop", r["stop"]]
        for col, v in r.items():
            if col.startswith("leg.") and v != "":
                cmd += ["--set", f"{col}={v}"]
        done = subprocess.run(cmd, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        s = json.loads(done.stdout)
        assert s["set"]["leg"]["scenario"] == r["leg.scenario"]
        assert s["set"]["leg"]["delay_steps"] == r["leg.delay_steps"]
        assert json.loads(r["rms_e_per_cycle"]) == s["rms_e_per_cycle"]
        assert float(r["initial_stop_s"]) == s["initial_stop_s"]
        assert int(r["safety_stop_count"]) == s["safety_stop_count"]
    # The patients differ, the legs too (same patient, another leg: another run).
    assert len({r["rms_e_per_cycle"] for r in rows}) == 9
    # 6 s runs: the initial stop ends at about 4.435 s; a paper run cannot see the push.
    verdicts = {r["key"]: success.judge(r) for r in rows}
    for r in rows:
        if r["leg.scenario"] == "paper":
            assert verdicts[r["key"]].kind == "run shorter than 271 s"
    written = [p.name for p in report.write(tmp_path / "runs.csv")]
    assert "success_by_parameter.png" in written

    done = subprocess.run(
        [sys.executable, "-m", "rehab_sweep", "success", str(tmp_path / "runs.csv")],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert "| paper | 3 | 3 | 0/3 (0 %) |" in done.stdout
