"""Sweep descriptions: a TOML file that names a virtual-patient population and a grid of
controller (and leg) parameters, expanded into runs.

    name = "example"
    seed = 7                # every draw below is reproducible from it
    stop = 30.0             # simulated seconds per run
    # step = 0.001          # communication step (default: the controller's DefaultExperiment)
    # sample = 40           # run a seeded random sample of this many runs instead of all
    # timeout = 600         # seconds one run may take before it is an error row

    [scenario]              # what every patient's scenario file shares
    period = 10.0           # task period the cycle numbers refer to
    # duration = 30.0       # default: stop
    # [[scenario.cycles]] / [[scenario.pushes]]: copied into every patient's file

    [population]            # the scenario's [patient] parameters: k_h, d_h, f_par, f_ort
    size = 8                # draws from the distributions (crossed with the grids)
    k_h = 20.0                                          # fixed
    d_h = [0.0, 5.0]                                    # a grid (or { grid = [...] })
    f_par = { dist = "normal", mean = -1.0, sd = 1.5 }  # drawn, seeded
    f_ort = { dist = "uniform", low = 0.0, high = 1.0 }

    [controller]            # a list is a grid axis, a scalar a fixed value
    a = [0.2, 0.2618]
    c = [-0.5, -0.1]

    [leg]                   # other leg parameters, the same way (not `scenario`)

The runs are the cartesian product patients x controller grid x leg grid (or a sample of it).
Each run has a key: a hash of everything that decides its result (patient, parameters, stop,
step, shared scenario), so a re-run of the sweep recognises the runs it already has.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import random
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

# The scenario's [patient] fields (src/plant/scenario.rs, `Behaviour`), with its defaults.
PATIENT_FIELDS = ("k_h", "d_h", "f_par", "f_ort")
PATIENT_DEFAULT = 0.0

DISTRIBUTIONS = {
    # name: (required keys, optional keys)
    "uniform": (("low", "high"), ()),
    "normal": (("mean", "sd"), ("min", "max")),
    "lognormal": (("mu", "sigma"), ("min", "max")),
    "choice": (("values",), ()),
}


class SpecError(ValueError):
    """A sweep description that cannot be expanded; the message says where and why."""


@dataclass(frozen=True)
class Run:
    """One co-simulation of the sweep."""

    index: int  # position in the full (unsampled) product
    patient_id: int  # which draw of the population
    patient: dict[str, float]
    controller: dict[str, Any]
    leg: dict[str, Any]
    stop: float
    step: float | None
    scenario: dict[str, Any]  # the shared part of the scenario file
    timeout: float | None = None
    key: str = field(default="", compare=False)

    def identity(self) -> dict[str, Any]:
        """Everything that decides the run's result (its key is a hash of this)."""
        return {
            "patient": self.patient,
            "controller": self.controller,
            "leg": self.leg,
            "stop": self.stop,
            "step": self.step,
            "scenario": self.scenario,
        }


def run_key(identity: dict[str, Any]) -> str:
    # Canonical JSON: sorted keys, floats as repr (exact), so equal runs hash equal.
    text = json.dumps(identity, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass
class Sweep:
    name: str
    seed: int
    runs: list[Run]
    total: int  # runs in the full product (before sampling)
    controller_axes: dict[str, list[Any]]  # grid axes with more than one value
    leg_axes: dict[str, list[Any]]
    source: str = ""

    @property
    def controller_names(self) -> list[str]:
        return sorted({k for r in self.runs for k in r.controller})

    @property
    def leg_names(self) -> list[str]:
        return sorted({k for r in self.runs for k in r.leg})


def _number(where: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise SpecError(f"{where}: expected a number, got {v!r}")
    return float(v)


def _draw(where: str, d: dict[str, Any], rng: random.Random) -> float:
    kind = d.get("dist")
    if kind not in DISTRIBUTIONS:
        raise SpecError(f"{where}: dist must be one of {', '.join(DISTRIBUTIONS)}, got {kind!r}")
    need, optional = DISTRIBUTIONS[kind]
    unknown = set(d) - {"dist", *need, *optional}
    if unknown:
        raise SpecError(f"{where}: unknown key(s) {', '.join(sorted(unknown))} for dist = {kind!r}")
    missing = [k for k in need if k not in d]
    if missing:
        raise SpecError(f"{where}: dist = {kind!r} needs {', '.join(missing)}")
    if kind == "choice":
        values = d["values"]
        if not isinstance(values, list) or not values:
            raise SpecError(f"{where}: values must be a non-empty list")
        return _number(where, rng.choice(values))
    if kind == "uniform":
        low, high = _number(where, d["low"]), _number(where, d["high"])
        if not low <= high:
            raise SpecError(f"{where}: need low <= high")
        return rng.uniform(low, high)
    if kind == "normal":
        x = rng.gauss(_number(where, d["mean"]), _number(where, d["sd"]))
    else:
        x = rng.lognormvariate(_number(where, d["mu"]), _number(where, d["sigma"]))
    # min/max clip the draw (a truncated tail piles up on the bound, which is usually what a
    # physical limit means).
    if "min" in d:
        x = max(x, _number(where, d["min"]))
    if "max" in d:
        x = min(x, _number(where, d["max"]))
    return x


def _axis(where: str, v: Any) -> list[Any] | None:
    """A grid axis (list of values), or None for a fixed value."""
    if isinstance(v, dict):
        if set(v) != {"grid"}:
            raise SpecError(f"{where}: a table here must be {{ grid = [...] }}")
        v = v["grid"]
        if not isinstance(v, list):
            raise SpecError(f"{where}: grid must be a list")
    if isinstance(v, list):
        if not v:
            raise SpecError(f"{where}: an empty grid has no runs")
        for x in v:
            if isinstance(x, (list, dict)):
                raise SpecError(f"{where}: grid values must be numbers, booleans or strings")
        return v
    return None


def _scalar(where: str, v: Any) -> Any:
    if isinstance(v, (list, dict)):
        raise SpecError(f"{where}: expected a number, a boolean or a string")
    return v


def _grid(where: str, table: dict[str, Any]) -> tuple[list[dict[str, Any]], dict[str, list]]:
    """The product of a [controller] or [leg] table: every combination, in the table's order."""
    fixed: dict[str, Any] = {}
    axes: dict[str, list[Any]] = {}
    for name, v in table.items():
        axis = _axis(f"{where}.{name}", v)
        if axis is None:
            fixed[name] = _scalar(f"{where}.{name}", v)
        else:
            axes[name] = axis
    combos = []
    for values in itertools.product(*axes.values()):
        combos.append({**fixed, **dict(zip(axes, values, strict=True))})
    return combos, {k: v for k, v in axes.items() if len(v) > 1}


def _population(spec: dict[str, Any], seed: int) -> list[tuple[int, dict[str, float]]]:
    pop = dict(spec.get("population", {}))
    size = pop.pop("size", None)
    unknown = set(pop) - set(PATIENT_FIELDS)
    if unknown:
        raise SpecError(
            f"[population]: unknown parameter(s) {', '.join(sorted(unknown))} "
            f"(the scenario's patient has {', '.join(PATIENT_FIELDS)})"
        )
    fixed: dict[str, float] = {}
    grids: dict[str, list[float]] = {}
    dists: dict[str, dict[str, Any]] = {}
    for name in PATIENT_FIELDS:
        where = f"population.{name}"
        v = pop.get(name, PATIENT_DEFAULT)
        if isinstance(v, dict) and "dist" in v:
            dists[name] = v
            continue
        axis = _axis(where, v)
        if axis is None:
            fixed[name] = _number(where, v)
        else:
            grids[name] = [_number(where, x) for x in axis]
    if size is None:
        size = 1 if not dists else None
        if size is None:
            raise SpecError("[population]: size is needed when a parameter has a distribution")
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise SpecError(f"population.size: expected an integer >= 1, got {size!r}")
    # One generator for the population, drawn patient by patient and field by field in a
    # fixed order, so draw i is the same whatever grids it is crossed with.
    rng = random.Random(seed)
    draws = []
    for _ in range(size):
        draws.append({name: _draw(f"population.{name}", d, rng) for name, d in dists.items()})
    patients = []
    pid = 0
    for draw in draws:
        for values in itertools.product(*grids.values()):
            p = {**fixed, **draw, **dict(zip(grids, values, strict=True))}
            patients.append((pid, {k: p[k] for k in PATIENT_FIELDS}))
            pid += 1
    return patients


def _scenario(spec: dict[str, Any], stop: float) -> dict[str, Any]:
    sc = dict(spec.get("scenario", {}))
    unknown = set(sc) - {"period", "duration", "cycles", "pushes", "description"}
    if unknown:
        raise SpecError(f"[scenario]: unknown key(s) {', '.join(sorted(unknown))}")
    if "patient" in sc:
        raise SpecError("[scenario]: the patient comes from [population]")
    out: dict[str, Any] = {
        "period": _number("scenario.period", sc.get("period", 10.0)),
        "duration": _number("scenario.duration", sc.get("duration", stop)),
    }
    if not out["period"] > 0 or not out["duration"] > 0:
        raise SpecError("[scenario]: period and duration must be > 0")
    for list_key in ("cycles", "pushes"):
        items = sc.get(list_key, [])
        if not isinstance(items, list) or not all(isinstance(i, dict) for i in items):
            raise SpecError(f"scenario.{list_key}: expected [[scenario.{list_key}]] tables")
        if items:
            out[list_key] = items
    if "description" in sc:
        out["description"] = str(sc["description"])
    return out


KNOWN_TOP = {
    "name",
    "seed",
    "stop",
    "step",
    "sample",
    "timeout",
    "scenario",
    "population",
    "controller",
    "leg",
}


def parse(text: str, source: str = "<sweep>") -> Sweep:
    """Expand the text of a sweep description into its runs."""
    try:
        spec = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(f"{source}: not valid TOML: {e}") from None
    unknown = set(spec) - KNOWN_TOP
    if unknown:
        raise SpecError(f"{source}: unknown key(s) {', '.join(sorted(unknown))}")
    name = str(spec.get("name", Path(source).stem))
    seed = spec.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise SpecError(f"{source}: seed must be an integer")
    if "stop" not in spec:
        raise SpecError(f"{source}: stop (simulated seconds per run) is required")
    stop = _number("stop", spec["stop"])
    if not (math.isfinite(stop) and stop > 0):
        raise SpecError("stop must be a finite number > 0")
    step = spec.get("step")
    if step is not None:
        step = _number("step", step)
        if not step > 0:
            raise SpecError("step must be > 0")
    timeout = spec.get("timeout")
    if timeout is not None:
        timeout = _number("timeout", timeout)
    for table in ("controller", "leg", "population", "scenario"):
        if not isinstance(spec.get(table, {}), dict):
            raise SpecError(f"{source}: {table} must be a table")
    if "scenario" in spec.get("leg", {}):
        raise SpecError("leg.scenario is written by the sweep from [population] and [scenario]")

    patients = _population(spec, seed)
    controllers, c_axes = _grid("controller", spec.get("controller", {}))
    legs, l_axes = _grid("leg", spec.get("leg", {}))
    scenario = _scenario(spec, stop)

    runs = []
    product = itertools.product(patients, controllers, legs)
    for index, ((pid, patient), ctrl, leg) in enumerate(product):
        r = Run(index, pid, patient, ctrl, leg, stop, step, scenario, timeout)
        runs.append(replace(r, key=run_key(r.identity())))
    total = len(runs)

    sample = spec.get("sample")
    if sample is not None:
        if isinstance(sample, bool) or not isinstance(sample, int) or sample < 1:
            raise SpecError(f"sample: expected an integer >= 1, got {sample!r}")
        if sample < total:
            # Its own generator, so sampling never changes the population's draws.
            picked = random.Random(f"sample-{seed}").sample(range(total), sample)
            runs = [runs[i] for i in sorted(picked)]
    keys = [r.key for r in runs]
    if len(set(keys)) != len(keys):
        raise SpecError(
            f"{source}: some runs are identical (a grid lists a value twice, or a "
            "distribution drew the same patient twice): each run must be distinct"
        )
    return Sweep(name, seed, runs, total, c_axes, l_axes, source)


def load(path: str | Path) -> Sweep:
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as e:
        raise SpecError(f"{path}: {e.strerror}") from None
    return parse(text, str(path))


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)  # shortest text that reads back as the same double
    if isinstance(v, str):
        return json.dumps(v)  # a JSON string is a valid TOML basic string
    raise TypeError(f"cannot write {v!r} to a scenario file")


def scenario_toml(run: Run) -> str:
    """The scenario file of one run's virtual patient, as the Leg2Dof `scenario` parameter
    reads it (src/plant/scenario.rs)."""
    sc = run.scenario
    p = ", ".join(f"{k} = {_toml_value(float(run.patient[k]))}" for k in PATIENT_FIELDS)
    lines = [
        f"name = {_toml_value('patient-' + run.key)}",
        f"description = {_toml_value(sc.get('description', 'virtual patient of a sweep'))}",
        f"period = {_toml_value(float(sc['period']))}",
        f"duration = {_toml_value(float(sc['duration']))}",
        f"patient = {{ {p} }}",
    ]
    for list_key in ("cycles", "pushes"):
        for item in sc.get(list_key, []):
            lines.append("")
            lines.append(f"[[{list_key}]]")
            for k, v in item.items():
                # cycle bounds are integers; every other field is a force or a time (f64)
                if list_key == "cycles" and k in ("from", "to"):
                    lines.append(f"{k} = {_toml_value(int(v))}")
                else:
                    lines.append(f"{k} = {_toml_value(float(v))}")
    return "\n".join(lines) + "\n"
