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

    [leg]                   # leg parameters: fixed, a grid, or drawn (then `size` is needed)
    # size = 25             # draws of the leg distributions (crossed with the leg grids)
    # m1 = { dist = "uniform", low = 6.0, high = 10.0 }
    # delay_steps = { dist = "integer", low = 0, high = 3 }   # both ends included

The runs are the cartesian product patients x controller grid x legs (or a sample of it), the
legs being the leg draws x the leg grid. Each leg parameter has a generator of its own, seeded
from `seed` and its name, so draw i of a parameter is the same whatever else the table holds.

The loop the two FMUs run in: a [loop] table, each entry fixed, a grid or drawn (then `size`
is needed), crossed with everything else:

    [loop]
    # size = 4                                     # draws of the loop distributions
    step = [0.001, 0.005, 0.02]                    # the communication step, s
    delay = { dist = "uniform", low = 0.0, high = 0.02 }   # the leg's sensor delay, s
    coupling = ["gauss-seidel", "jacobi"]          # rehab-cosim --coupling

The leg delays its readings by whole communication steps: a run's `leg.delay_steps` is
round(delay / step), halves up, and its `loop.delay` the delay that makes (delay_steps x step).
Loop settings that come out the same (at a 20 ms step, 0 and 5 ms are both no delay) are one
run. `loop.step` and the top-level `step` are the same setting (give one), and a delay in
[loop] replaces `leg.delay_steps` (give one).

A built-in scenario per run instead of generated patients: `[leg] scenario = "weak"` or a grid
of them (`scenario = ["weak", "strong", "paper"]`, names from BUILTIN_SCENARIOS); the sweep then
has no [population] nor [scenario] table, and `stop` may be a table of stops per scenario:

    stop = { paper = 280.0, weak = 120.0, strong = 120.0 }   # `default = ...` for the others

Each run has a key: a hash of everything that decides its result (patient, parameters, stop,
step, the loop, shared scenario), so a re-run of the sweep recognises the runs it already has;
the extensions above add nothing to the key of a description that does not use them.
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
    "integer": (("low", "high"), ()),  # a whole number in [low, high], both ends included
}

# The Leg2Dof `scenario` parameter's built-in virtual patients (src/plant/scenario.rs).
BUILTIN_SCENARIOS = ("paper", "passive", "weak", "strong")

# [loop]: what it sets, rehab-cosim's couplings (--coupling), and Leg2Dof's largest delay_steps.
LOOP_FIELDS = ("step", "delay", "coupling")
COUPLINGS = ("gauss-seidel", "jacobi")
MAX_DELAY_STEPS = 1000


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
    leg_id: int = 0  # which draw of [leg]'s distributions (0 when it has none)
    # [loop]'s step, delay (as the leg applies it) and coupling, those the sweep gives
    loop: dict[str, Any] = field(default_factory=dict)
    key: str = field(default="", compare=False)

    @property
    def builtin_scenario(self) -> str | None:
        """The built-in scenario the run uses instead of a generated patient file, if any."""
        v = self.leg.get("scenario")
        return str(v) if v is not None else None

    @property
    def coupling(self) -> str | None:
        """rehab-cosim's --coupling for the run, None for its default."""
        v = self.loop.get("coupling")
        return str(v) if v is not None else None

    def identity(self) -> dict[str, Any]:
        """Everything that decides the run's result (its key is a hash of this)."""
        out = {
            "patient": self.patient,
            "controller": self.controller,
            "leg": self.leg,
            "stop": self.stop,
            "step": self.step,
            "scenario": self.scenario,
        }
        if self.loop:
            out["loop"] = self.loop
        return out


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
    leg_drawn: list[str] = field(default_factory=list)  # leg parameters with a distribution
    loop_axes: dict[str, list[Any]] = field(default_factory=dict)
    loop_drawn: list[str] = field(default_factory=list)
    # [loop] settings that came out the same as an earlier one (a delay in whole steps)
    loop_merged: int = 0

    @property
    def controller_names(self) -> list[str]:
        return sorted({k for r in self.runs for k in r.controller})

    @property
    def leg_names(self) -> list[str]:
        return sorted({k for r in self.runs for k in r.leg})

    @property
    def loop_names(self) -> list[str]:
        return [k for k in LOOP_FIELDS if any(k in r.loop for r in self.runs)]


def _number(where: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise SpecError(f"{where}: expected a number, got {v!r}")
    return float(v)


def _integer(where: str, v: Any) -> int:
    if isinstance(v, bool) or not isinstance(v, int):
        raise SpecError(f"{where}: expected an integer, got {v!r}")
    return v


def _draw(where: str, d: dict[str, Any], rng: random.Random, numeric: bool = True) -> Any:
    """One draw of the distribution `d`. `numeric`: a choice's value must be a number (and is
    read as a float); otherwise it is kept as it is (an integer, a boolean, a string)."""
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
        if numeric:
            return _number(where, rng.choice(values))
        return _scalar(where, rng.choice(values))
    if kind == "integer":
        low, high = _integer(f"{where}.low", d["low"]), _integer(f"{where}.high", d["high"])
        if not low <= high:
            raise SpecError(f"{where}: need low <= high")
        return rng.randint(low, high)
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


def _legs(
    table: dict[str, Any], seed: int
) -> tuple[list[tuple[int, dict[str, Any]]], dict[str, list], list[str]]:
    """The legs of a [leg] table: (leg_id, parameters) for each draw x grid combination, the
    grid axes with more than one value, and the names of the drawn parameters.

    Without a distribution this is `_grid`'s product, in the same order, all with leg_id 0."""
    table = dict(table)
    size = table.pop("size", None)
    fixed: dict[str, Any] = {}
    axes: dict[str, list[Any]] = {}
    dists: dict[str, dict[str, Any]] = {}
    for name, v in table.items():
        where = f"leg.{name}"
        if isinstance(v, dict) and "dist" in v:
            dists[name] = v
            continue
        axis = _axis(where, v)
        if axis is None:
            fixed[name] = _scalar(where, v)
        else:
            axes[name] = axis
    if size is None:
        if dists:
            raise SpecError("[leg]: size is needed when a leg parameter has a distribution")
        size = 1
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise SpecError(f"leg.size: expected an integer >= 1, got {size!r}")
    if size > 1 and not dists:
        raise SpecError("leg.size: more than one draw, but no leg parameter has a distribution")
    # One generator per parameter, seeded from the sweep's seed and the parameter's name: a
    # parameter's draws do not depend on the table's order or on the other parameters, and
    # never on the population's generator.
    draws: list[dict[str, Any]] = [{} for _ in range(size)]
    for name, d in dists.items():
        rng = random.Random(f"leg-{seed}-{name}")
        for draw in draws:
            draw[name] = _draw(f"leg.{name}", d, rng, numeric=False)
    legs = []
    for leg_id, draw in enumerate(draws):
        for values in itertools.product(*axes.values()):
            legs.append((leg_id, {**fixed, **draw, **dict(zip(axes, values, strict=True))}))
    return legs, {k: v for k, v in axes.items() if len(v) > 1}, list(dists)


def delay_steps(delay: float, step: float) -> int:
    """A sensor delay in whole communication steps, as Leg2Dof's `delay_steps` takes it:
    delay / step to the nearest whole number, halves up (half a step or more is a step; the
    1e-9 keeps a half that floating point puts a hair below it, 0.005 / 0.01, a half)."""
    return int(math.floor(delay / step + 0.5 + 1e-9))


def _loop_value(where: str, name: str, v: Any) -> Any:
    """One [loop] value, checked: a step > 0 s, a delay >= 0 s, a coupling rehab-cosim knows."""
    if name == "coupling":
        if v not in COUPLINGS:
            raise SpecError(
                f"{where}: {v!r} is not a coupling (rehab-cosim --coupling takes "
                f"{' or '.join(COUPLINGS)})"
            )
        return v
    x = _number(where, v)
    if name == "step" and not (math.isfinite(x) and x > 0):
        raise SpecError(f"{where}: the communication step must be a finite number of s > 0")
    if name == "delay" and not (math.isfinite(x) and x >= 0):
        raise SpecError(f"{where}: the sensor delay must be a finite number of s >= 0")
    return x


def _loops(
    table: dict[str, Any], seed: int, top_step: float | None
) -> tuple[list[dict[str, Any]], dict[str, list], list[str], int]:
    """The loops of a [loop] table: for each draw x grid combination its step, delay and
    coupling (those the table gives; the delay as the leg applies it, with `delay_steps`
    beside it), settings that come out the same merged into the first; the grid axes with
    more than one value; the drawn names; how many settings were merged.

    Without a [loop] table this is one loop that sets nothing."""
    table = dict(table)
    size = table.pop("size", None)
    unknown = set(table) - set(LOOP_FIELDS)
    if unknown:
        raise SpecError(
            f"[loop]: unknown key(s) {', '.join(sorted(unknown))} "
            f"(it takes {', '.join(LOOP_FIELDS)} and size)"
        )
    if "step" in table and top_step is not None:
        raise SpecError("step is given twice, at the top level and as loop.step: keep one")
    fixed: dict[str, Any] = {}
    axes: dict[str, list[Any]] = {}
    dists: dict[str, dict[str, Any]] = {}
    for name in LOOP_FIELDS:
        if name not in table:
            continue
        v, where = table[name], f"loop.{name}"
        if isinstance(v, dict) and "dist" in v:
            dists[name] = v
            continue
        axis = _axis(where, v)
        if axis is None:
            fixed[name] = _loop_value(where, name, _scalar(where, v))
        else:
            axes[name] = [_loop_value(where, name, x) for x in axis]
    if size is None:
        if dists:
            raise SpecError("[loop]: size is needed when a loop setting has a distribution")
        size = 1
    if isinstance(size, bool) or not isinstance(size, int) or size < 1:
        raise SpecError(f"loop.size: expected an integer >= 1, got {size!r}")
    if size > 1 and not dists:
        raise SpecError("loop.size: more than one draw, but no loop setting has a distribution")
    draws: list[dict[str, Any]] = [{} for _ in range(size)]
    for name, d in dists.items():
        # its own generator, as a leg parameter has
        rng = random.Random(f"loop-{seed}-{name}")
        for draw in draws:
            where = f"loop.{name}"
            draw[name] = _loop_value(where, name, _draw(where, d, rng, numeric=name != "coupling"))
    loops: list[dict[str, Any]] = []
    seen: set[tuple] = set()
    merged = 0
    for draw in draws:
        for values in itertools.product(*axes.values()):
            lp = {**fixed, **draw, **dict(zip(axes, values, strict=True))}
            lp = {k: lp[k] for k in LOOP_FIELDS if k in lp}
            if "delay" in lp:
                step = lp.get("step", top_step)
                if step is None:
                    raise SpecError(
                        "loop.delay needs the communication step to count it in steps: "
                        "give loop.step (or the top-level step)"
                    )
                n = delay_steps(lp["delay"], step)
                if n > MAX_DELAY_STEPS:
                    raise SpecError(
                        f"loop.delay = {lp['delay']!r} s is {n} steps of {step!r} s; Leg2Dof's "
                        f"delay_steps takes 0 to {MAX_DELAY_STEPS}"
                    )
                lp["delay"] = round(n * step, 12)
                lp["delay_steps"] = n
            same = tuple(sorted(lp.items()))
            if same in seen:
                merged += 1
                continue
            seen.add(same)
            loops.append(lp)
    return loops, {k: v for k, v in axes.items() if len(v) > 1}, list(dists), merged


def _builtin_scenarios(table: dict[str, Any]) -> list[str] | None:
    """The built-in scenario names [leg] `scenario` can take, or None if it is not set."""
    if "scenario" not in table:
        return None
    v = table["scenario"]
    if isinstance(v, dict) and "dist" in v:
        values = v.get("values", []) if v.get("dist") == "choice" else None
        if values is None:
            raise SpecError('leg.scenario: only { dist = "choice", values = [...] } can draw it')
    else:
        values = _axis("leg.scenario", v) or [v]
    for x in values:
        if x not in BUILTIN_SCENARIOS:
            raise SpecError(
                f"leg.scenario: {x!r} is not a built-in scenario ({', '.join(BUILTIN_SCENARIOS)});"
                " a sweep's own patients come from [population] and [scenario]"
            )
    return list(values)


def _stops(where: str, v: Any, scenarios: list[str] | None) -> dict[str, float] | float:
    """`stop`: a number, or (with a built-in scenario per run) a table of stops per scenario,
    `default` for the ones it does not name."""

    def one(w: str, x: Any) -> float:
        x = _number(w, x)
        if not (math.isfinite(x) and x > 0):
            raise SpecError(f"{w} must be a finite number > 0")
        return x

    if not isinstance(v, dict):
        return one(where, v)
    if scenarios is None:
        raise SpecError(f"{where}: a table of stops per scenario needs leg.scenario")
    unknown = set(v) - {*BUILTIN_SCENARIOS, "default"}
    if unknown:
        raise SpecError(
            f"{where}: unknown scenario(s) {', '.join(sorted(unknown))} "
            f"(built-in: {', '.join(BUILTIN_SCENARIOS)}; or default)"
        )
    stops = {k: one(f"{where}.{k}", x) for k, x in v.items()}
    missing = sorted({s for s in scenarios if s not in stops and "default" not in stops})
    if missing:
        raise SpecError(f"{where}: no stop for scenario(s) {', '.join(missing)} (and no default)")
    return stops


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
    "loop",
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
    for table in ("controller", "leg", "loop", "population", "scenario"):
        if not isinstance(spec.get(table, {}), dict):
            raise SpecError(f"{source}: {table} must be a table")
    builtin = _builtin_scenarios(spec.get("leg", {}))
    if builtin is not None and ("population" in spec or "scenario" in spec):
        raise SpecError(
            "leg.scenario (a built-in scenario per run) cannot be combined with [population] "
            "or [scenario]: the patients of those are written by the sweep into leg.scenario"
        )
    stops = _stops("stop", spec["stop"], builtin)
    step = spec.get("step")
    if step is not None:
        step = _number("step", step)
        if not step > 0:
            raise SpecError("step must be > 0")
    timeout = spec.get("timeout")
    if timeout is not None:
        timeout = _number("timeout", timeout)

    controllers, c_axes = _grid("controller", spec.get("controller", {}))
    legs, l_axes, drawn = _legs(spec.get("leg", {}), seed)
    loops, loop_axes, loop_drawn, merged = _loops(spec.get("loop", {}), seed, step)
    if "delay" in spec.get("loop", {}) and "delay_steps" in spec.get("leg", {}):
        raise SpecError(
            "the sensor delay is given twice, as loop.delay (s) and leg.delay_steps "
            "(communication steps): keep one"
        )
    if builtin is None:
        assert isinstance(stops, float)
        patients = _population(spec, seed)
        scenario = _scenario(spec, stops)
    else:
        # The built-in scenario is the patient: no generated file, nothing shared.
        patients, scenario = [(0, {})], {}

    def stop_of(leg: dict[str, Any]) -> float:
        if isinstance(stops, float):
            return stops
        return stops.get(str(leg["scenario"]), stops.get("default", math.nan))

    runs = []
    product = itertools.product(patients, controllers, legs, loops)
    for index, ((pid, patient), ctrl, (leg_id, leg), lp) in enumerate(product):
        lp = dict(lp)
        if "delay_steps" in lp:
            leg = {**leg, "delay_steps": lp.pop("delay_steps")}
        run_step = lp.get("step", step)
        r = Run(
            index, pid, patient, ctrl, leg, stop_of(leg), run_step, scenario, timeout, leg_id, lp
        )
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
            "distribution drew the same patient or leg twice): each run must be distinct"
        )
    return Sweep(
        name, seed, runs, total, c_axes, l_axes, source, drawn, loop_axes, loop_drawn, merged
    )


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
