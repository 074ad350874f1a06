//! Pieces both variable tables use: the units of `UnitDefinitions` and constructors for the
//! common kinds of rows.

use fmi_export::variables::{Access, Causality, Initial, Unit, Variability, Variable};

/// Every unit either model declares, with its SI base-unit exponents.
pub const UNITS: &[Unit] = &[
    Unit {
        name: "1",
        kg: 0,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
    },
    Unit {
        name: "1/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "s",
        kg: 0,
        m: 0,
        s: 1,
        rad: 0,
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "kg.m2",
        kg: 1,
        m: 2,
        s: 0,
        rad: 0,
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N/m",
        kg: 1,
        m: 0,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.s/m",
        kg: 1,
        m: 0,
        s: -1,
        rad: 0,
    },
    Unit {
        name: "N.m",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
    },
    Unit {
        name: "N.m/rad",
        kg: 1,
        m: 2,
        s: -2,
        rad: -1,
    },
    Unit {
        name: "N.m.s/rad",
        kg: 1,
        m: 2,
        s: -1,
        rad: -1,
    },
    Unit {
        name: "N.m.s/rad3",
        kg: 1,
        m: 2,
        s: -1,
        rad: -3,
    },
    Unit {
        name: "N.m/rad3",
        kg: 1,
        m: 2,
        s: -2,
        rad: -3,
    },
    Unit {
        name: "N.m.s4/rad3",
        kg: 1,
        m: 2,
        s: 2,
        rad: -3,
    },
    Unit {
        name: "N.m.s2/rad3",
        kg: 1,
        m: 2,
        s: 0,
        rad: -3,
    },
];

/// A fixed parameter row with no unit, bounds or dependencies; the constructors below change
/// what differs.
const fn row<M>(name: &'static str, description: &'static str, access: Access<M>) -> Variable<M> {
    Variable {
        name,
        causality: Causality::Parameter,
        variability: Variability::Fixed,
        initial: None,
        unit: None,
        description,
        min: None,
        max: None,
        depends_on: None,
        access,
    }
}

/// A continuous Real input; its start value is what the getter reads from a new instance.
pub const fn real_input<M>(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    Variable {
        causality: Causality::Input,
        variability: Variability::Continuous,
        unit: Some(unit),
        ..row(name, description, Access::Real(get, Some(set)))
    }
}

/// An output calculated from the inputs in initialization mode; discrete, as the sampled
/// controller's outputs change only at communication points.
const fn output<M>(
    name: &'static str,
    description: &'static str,
    access: Access<M>,
    depends_on: Option<&'static [&'static str]>,
) -> Variable<M> {
    Variable {
        causality: Causality::Output,
        variability: Variability::Discrete,
        initial: Some(Initial::Calculated),
        depends_on,
        ..row(name, description, access)
    }
}

/// A Real output (see [`output`]).
pub const fn out_real<M>(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    get: fn(&M) -> f64,
    depends_on: Option<&'static [&'static str]>,
) -> Variable<M> {
    Variable {
        unit: Some(unit),
        ..output(name, description, Access::Real(get, None), depends_on)
    }
}

/// An Integer output (see [`output`]).
pub const fn out_int<M>(
    name: &'static str,
    description: &'static str,
    get: fn(&M) -> i32,
    depends_on: Option<&'static [&'static str]>,
) -> Variable<M> {
    output(name, description, Access::Integer(get, None), depends_on)
}

/// The same row, declared continuous (a plant's state outputs).
pub const fn continuous<M>(mut v: Variable<M>) -> Variable<M> {
    v.variability = Variability::Continuous;
    v
}

/// A fixed Real parameter.
pub const fn fixed_real<M>(
    name: &'static str,
    unit: &'static str,
    description: &'static str,
    get: fn(&M) -> f64,
    set: fn(&mut M, f64),
) -> Variable<M> {
    Variable {
        unit: Some(unit),
        ..row(name, description, Access::Real(get, Some(set)))
    }
}

/// A fixed Integer parameter.
pub const fn fixed_int<M>(
    name: &'static str,
    description: &'static str,
    get: fn(&M) -> i32,
    set: fn(&mut M, i32),
) -> Variable<M> {
    row(name, description, Access::Integer(get, Some(set)))
}

/// The rows of `parts`, one after the other: a table assembled from pieces declared apart (the
/// parameters of a spec table, say), in value-reference order. `N` is the total count.
pub const fn concat<M, const N: usize>(parts: &[&[Variable<M>]]) -> [Variable<M>; N] {
    let mut all = [parts[0][0]; N];
    let mut at = 0;
    let mut p = 0;
    while p < parts.len() {
        let mut i = 0;
        while i < parts[p].len() {
            all[at] = parts[p][i];
            at += 1;
            i += 1;
        }
        p += 1;
    }
    assert!(at == N, "the parts hold more or fewer rows than the table");
    all
}
