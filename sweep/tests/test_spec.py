"""Sweep descriptions: how a population and a controller grid expand into runs."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from rehab_sweep import spec

BASE = """
name = "t"
seed = 3
stop = 20.0
[scenario]
period = 10.0
[population]
size = 4
k_h = 20.0
d_h = [0.0, 5.0]
f_par = { dist = "normal", mean = -1.0, sd = 1.5 }
f_ort = { dist = "uniform", low = 0.0, high = 1.0 }
[controller]
a = [0.2, 0.2618, 0.35]
c = [-0.5, -0.1]
d = -0.8
"""


def test_the_product_of_population_and_grid():
    s = spec.parse(BASE)
    # 4 draws x 2 d_h values = 8 patients; x 3 a x 2 c = 48 runs
    assert len(s.runs) == s.total == 48
    assert sorted({r.patient_id for r in s.runs}) == list(range(8))
    assert {(r.controller["a"], r.controller["c"]) for r in s.runs} == {
        (a, c) for a in (0.2, 0.2618, 0.35) for c in (-0.5, -0.1)
    }
    assert all(r.controller["d"] == -0.8 for r in s.runs)
    assert {r.patient["d_h"] for r in s.runs} == {0.0, 5.0}
    assert all(r.patient["k_h"] == 20.0 for r in s.runs)
    assert all(0.0 <= r.patient["f_ort"] <= 1.0 for r in s.runs)
    assert s.controller_axes == {"a": [0.2, 0.2618, 0.35], "c": [-0.5, -0.1]}
    assert s.controller_names == ["a", "c", "d"]
    # every run distinct, keys included
    assert len({r.key for r in s.runs}) == 48


def test_draws_are_seeded_and_independent_of_the_grids():
    a, b = spec.parse(BASE), spec.parse(BASE)
    assert [r.patient for r in a.runs] == [r.patient for r in b.runs]
    assert [r.key for r in a.runs] == [r.key for r in b.runs]
    other = spec.parse(BASE.replace("seed = 3", "seed = 4"))
    assert {r.patient["f_par"] for r in other.runs} != {r.patient["f_par"] for r in a.runs}
    # Another controller grid keeps every patient, and the runs both sweeps share keep
    # their key (so a re-run of an extended sweep skips them).
    wider = spec.parse(BASE.replace("c = [-0.5, -0.1]", "c = [-0.5, -0.1, 0.2]"))
    assert {tuple(r.patient.values()) for r in wider.runs} == {
        tuple(r.patient.values()) for r in a.runs
    }
    assert {r.key for r in a.runs} < {r.key for r in wider.runs}


def test_keys_change_with_anything_that_changes_the_result():
    base = spec.parse(BASE).runs[0]
    for old, new in [
        ("stop = 20.0", "stop = 21.0"),
        ("period = 10.0", "period = 5.0"),
        ("d = -0.8", "d = -0.9"),
        ("k_h = 20.0", "k_h = 21.0"),
    ]:
        changed = spec.parse(BASE.replace(old, new)).runs[0]
        assert changed.key != base.key, new
    # The sweep's name is not part of a run.
    assert spec.parse(BASE.replace('name = "t"', 'name = "u"')).runs[0].key == base.key


def test_a_sample_is_a_seeded_subset():
    full = spec.parse(BASE)
    s = spec.parse(BASE.replace('name = "t"', 'name = "t"\nsample = 10'))
    assert len(s.runs) == 10 and s.total == 48
    assert {r.key for r in s.runs} <= {r.key for r in full.runs}
    again = spec.parse(BASE.replace('name = "t"', 'name = "t"\nsample = 10'))
    assert [r.key for r in again.runs] == [r.key for r in s.runs]
    assert [r.index for r in s.runs] == sorted(r.index for r in s.runs)
    # A sample larger than the product is the product.
    assert len(spec.parse(BASE.replace('name = "t"', "sample = 1000")).runs) == 48


def test_distributions():
    text = """
stop = 1.0
[population]
size = 400
k_h = { dist = "choice", values = [10.0, 20.0] }
d_h = { dist = "lognormal", mu = 1.0, sigma = 0.5, max = 5.0 }
f_par = { dist = "normal", mean = -1.0, sd = 2.0, min = -2.0 }
f_ort = { dist = "uniform", low = 0.2, high = 0.4 }
"""
    runs = spec.parse(text).runs
    assert len(runs) == 400
    assert {r.patient["k_h"] for r in runs} == {10.0, 20.0}
    assert all(0 < r.patient["d_h"] <= 5.0 for r in runs)
    assert min(r.patient["f_par"] for r in runs) == -2.0  # clipped at min
    assert max(r.patient["f_par"] for r in runs) > 1.0
    assert all(0.2 <= r.patient["f_ort"] <= 0.4 for r in runs)
    mean = sum(r.patient["f_ort"] for r in runs) / 400
    assert abs(mean - 0.3) < 0.01


@pytest.mark.parametrize(
    "change, message",
    [
        (("k_h = 20.0", "k_x = 20.0"), "unknown parameter(s) k_x"),
        (('dist = "normal", mean = -1.0, sd = 1.5', 'dist = "normal", mean = -1.0'), "needs sd"),
        (('dist = "normal"', 'dist = "gauss"'), "dist must be one of"),
        (("size = 4\n", ""), "size is needed"),
        (("stop = 20.0", "stop = -1.0"), "stop must be"),
        (("c = [-0.5, -0.1]", "c = [-0.5, -0.5]"), "identical"),
        (("c = [-0.5, -0.1]", "c = []"), "empty grid"),
        (
            # a built-in scenario per run has no generated patients to go with
            ("d = -0.8", "d = -0.8\n[leg]\nscenario = 'weak'"),
            "cannot be combined with [population]",
        ),
        (("seed = 3", "seed = 3\nbogus = 1"), "unknown key(s) bogus"),
        (("stop = 20.0", "stop = 20.0\nstop2 = 1"), "unknown key(s) stop2"),
        (("period = 10.0", "period = 0.0"), "must be > 0"),
        (("[controller]", "[controller]\ng = { lo = 1 }"), "grid"),
    ],
)
def test_bad_descriptions_say_what_is_wrong(change, message):
    with pytest.raises(spec.SpecError) as e:
        spec.parse(BASE.replace(*change), "bad.toml")
    assert message in str(e.value), str(e.value)


def test_not_toml_and_missing_file():
    with pytest.raises(spec.SpecError, match="not valid TOML"):
        spec.parse("a = = 1", "x.toml")
    with pytest.raises(spec.SpecError, match="x.toml"):
        spec.load(Path("/nonexistent/x.toml"))


def test_the_scenario_file_of_a_run_reads_back_exactly():
    text = (
        BASE
        + """
[[scenario.cycles]]
from = 2
to = 3
f_par = 1.0
[[scenario.pushes]]
start = 12.5
duration = 2.0
ramp = 0.25
f_ort = 40
"""
    )
    s = spec.parse(text)
    for r in s.runs[:5]:
        doc = tomllib.loads(spec.scenario_toml(r))
        assert doc["patient"] == r.patient  # every digit
        assert doc["period"] == 10.0 and doc["duration"] == 20.0  # duration defaults to stop
        assert doc["cycles"] == [{"from": 2, "to": 3, "f_par": 1.0}]
        assert doc["pushes"] == [{"start": 12.5, "duration": 2.0, "ramp": 0.25, "f_ort": 40.0}]
        assert doc["name"] == f"patient-{r.key}"
    # An awkward float survives too.
    r = s.runs[0]
    odd = spec.Run(
        r.index,
        r.patient_id,
        {**r.patient, "f_par": 0.1 + 0.2},
        r.controller,
        r.leg,
        r.stop,
        r.step,
        r.scenario,
    )
    assert tomllib.loads(spec.scenario_toml(odd))["patient"]["f_par"] == 0.1 + 0.2


def test_the_example_sweep_expands():
    example = Path(__file__).resolve().parents[1] / "examples" / "small.toml"
    s = spec.load(example)
    assert s.name == "small" and len(s.runs) == 48
