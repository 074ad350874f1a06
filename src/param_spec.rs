//! One parameter as one declaration: its name (as the FMU calls it), unit, whether it may
//! change while the model runs, its range, its description and where its value lives. The
//! controller ([`crate::controller::param_table`]) and the leg ([`crate::models::leg`]) declare
//! their parameters with it, so that a model's variable table, the `min`/`max` of its
//! modelDescription.xml and its check before a run all read the same declaration.

use crate::range::Range;

/// One parameter of type `T` (`f64` or `bool`) whose value lives in an `O` (the controller's
/// `Params`, the leg's model).
pub struct ParamSpec<O: 'static, T: 'static> {
    /// The name the FMU gives it.
    pub name: &'static str,
    /// Unit of a Real; `None` for a Boolean.
    pub unit: Option<&'static str>,
    /// May it change while the model runs (between steps)?
    pub tunable: bool,
    pub range: Range,
    pub description: &'static str,
    /// Where it lives in `O`.
    pub get: fn(&O) -> T,
    pub set: fn(&mut O, T),
}

/// The first of `specs` whose value in `o` lies outside its range: its name, and its range
/// with the value it has. The one range check of every model that declares its parameters
/// here, before a run and on a restored state.
pub fn out_of_range<O>(specs: &[ParamSpec<O, f64>], o: &O) -> Option<(&'static str, String)> {
    specs.iter().find_map(|spec| {
        let v = (spec.get)(o);
        (!spec.range.contains(v)).then(|| (spec.name, format!("{}, is {v}", spec.range)))
    })
}
