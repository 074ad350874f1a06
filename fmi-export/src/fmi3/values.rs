//! fmi3Get*/fmi3Set* and the variable dependencies, against the same variable table and with
//! the checks, setters and undo both faces share (`crate::assign`). FMI 3.0 names
//! the types differently (Real → Float64, Integer → Int32) and adds the independent variable
//! `time`, whose value reference is the table's length, one past the last row.
//!
//! A set is all-or-nothing, as in FMI 2.0.

use super::fmi3String;
use super::instance::Instance;
use super::state_machine::{Call, State};
use crate::assign::{
    check_value, no_setter, who, write, CBoolean, SetValues, Undo, Write, FAST_VALUES,
};
use crate::model::FmuModel;
use crate::status::Status;
use crate::variables::{Access, Causality, VarType, Variability, Variable};
use libc::c_int;
use std::ffi::{CStr, CString};

/// The name FMI 3.0 gives a variable type of the table.
pub(crate) fn type_name(t: VarType) -> &'static str {
    match t {
        VarType::Real => "Float64",
        VarType::Integer => "Int32",
        VarType::Boolean => "Boolean",
        VarType::String => "String",
        // No table row has this type (`Access` has no such variant).
        VarType::Enumeration => "Enumeration",
    }
}

/// The name and description of the independent variable the layer adds to every model.
pub(crate) const TIME_NAME: &str = "time";
pub(crate) const TIME_DESCRIPTION: &str = "simulation time, the independent variable";

/// The value reference of `time`: one past the table's last row, so that every row keeps its
/// FMI 2.0 value reference.
pub(crate) fn time_vr<M: FmuModel>() -> u32 {
    M::VARIABLES.len() as u32
}

/// The values of an fmi3Set* call. Booleans arrive as the bytes of C `bool`s, read as `u8`
/// so that a byte other than 0 or 1 is a value, not undefined behaviour.
pub(crate) enum Set<'a> {
    Float64(&'a [f64]),
    Int32(&'a [i32]),
    Boolean(&'a [u8]),
    String(&'a [Option<&'a CStr>]),
}

/// Where an fmi3Get* call writes.
pub(crate) enum Get<'a> {
    Float64(&'a mut [f64]),
    Int32(&'a mut [i32]),
    Boolean(&'a mut [bool]),
    String(&'a mut [fmi3String]),
}

impl Set<'_> {
    fn len(&self) -> usize {
        match self {
            Set::Float64(v) => v.len(),
            Set::Int32(v) => v.len(),
            Set::Boolean(v) => v.len(),
            Set::String(v) => v.len(),
        }
    }

    fn var_type(&self) -> VarType {
        match self {
            Set::Float64(_) => VarType::Real,
            Set::Int32(_) => VarType::Integer,
            Set::Boolean(_) => VarType::Boolean,
            Set::String(_) => VarType::String,
        }
    }
}

impl Get<'_> {
    fn len(&self) -> usize {
        match self {
            Get::Float64(v) => v.len(),
            Get::Int32(v) => v.len(),
            Get::Boolean(v) => v.len(),
            Get::String(v) => v.len(),
        }
    }

    fn var_type(&self) -> VarType {
        match self {
            Get::Float64(_) => VarType::Real,
            Get::Int32(_) => VarType::Integer,
            Get::Boolean(_) => VarType::Boolean,
            Get::String(_) => VarType::String,
        }
    }
}

/// The out-arrays of fmi3GetVariableDependencies, `nDependencies` elements each.
pub(crate) struct Dependencies<'a> {
    pub(crate) element_indices_of_dependent: &'a mut [usize],
    pub(crate) independents: &'a mut [u32],
    pub(crate) element_indices_of_independents: &'a mut [usize],
    pub(crate) kinds: &'a mut [c_int],
}

/// A row of the table, or `time`.
enum Row<M: 'static> {
    Variable(&'static Variable<M>),
    Time,
}

/// FMI 3.0's `bool`, read as its byte: any byte but 0 is true, as C reads it.
impl CBoolean for u8 {
    fn truth(self) -> Option<bool> {
        Some(self != 0)
    }

    fn refusal(self) -> String {
        format!("{self} is not a Boolean")
    }
}

// The hit is the hot path of every get and set: inlined, and the misses' messages built out
// of line (an outlined lookup returning the message's String cost more than the values'
// own reads and writes).
#[inline]
fn lookup<M: FmuModel>(vr: u32, expected: VarType) -> Result<Row<M>, String> {
    match M::VARIABLES.get(vr as usize) {
        Some(var) if var.var_type() == expected => Ok(Row::Variable(var)),
        _ => lookup_miss::<M>(vr, expected),
    }
}

#[cold]
#[inline(never)]
fn lookup_miss<M: FmuModel>(vr: u32, expected: VarType) -> Result<Row<M>, String> {
    let table = M::VARIABLES;
    match table.get(vr as usize) {
        Some(var) => Err(format!(
            "{} is a {} variable, not {}",
            who(var, vr),
            type_name(var.var_type()),
            type_name(expected)
        )),
        None if vr == time_vr::<M>() => {
            if expected == VarType::Real {
                Ok(Row::Time)
            } else {
                Err(format!(
                    "\"{TIME_NAME}\" (vr {vr}) is a Float64 variable, not {}",
                    type_name(expected)
                ))
            }
        }
        None => Err(unknown(table.len(), vr)),
    }
}

fn unknown(len: usize, vr: u32) -> String {
    format!(
        "unknown value reference {vr} (this model has value references 0 to {len}, \
         {len} being \"{TIME_NAME}\")"
    )
}

impl<M: FmuModel> Instance<M> {
    /// The common checks of a getter or setter: state, NULL arrays, and one value per value
    /// reference (every variable of this FMU is a scalar). The value references and the
    /// values, when they pass: the call's arrays are taken apart once, here.
    /// Inlined into every get and set, the refusals kept out of line.
    #[inline]
    fn enter_values<'a, V>(
        &mut self,
        call: Call,
        vr: Option<&'a [u32]>,
        values: Option<V>,
        len: impl Fn(&V) -> usize,
    ) -> Option<(&'a [u32], V)> {
        if !self.enter(call) {
            return None;
        }
        match (vr, values) {
            (Some(vr), Some(values)) if len(&values) == vr.len() => Some((vr, values)),
            (vr, values) => {
                self.refuse_values(call, vr, values.as_ref().map(len));
                None
            }
        }
    }

    #[cold]
    #[inline(never)]
    fn refuse_values(&mut self, call: Call, vr: Option<&[u32]>, n_values: Option<usize>) {
        let Some(vr) = vr else {
            self.fail(call, "valueReferences[] is NULL but nValueReferences > 0");
            return;
        };
        let Some(n) = n_values else {
            self.fail(call, "values[] is NULL but nValues > 0");
            return;
        };
        // only called when a check failed: here it is the count
        self.fail(
            call,
            format_args!(
                "nValues = {n} differs from nValueReferences = {}; every variable of this \
                 FMU is a scalar",
                vr.len()
            ),
        );
    }

    pub(crate) fn get_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        out: Option<Get<'_>>,
    ) -> Status {
        let Some((vr, mut out)) = self.enter_values(call, vr, out, Get::len) else {
            return Status::Error;
        };
        if let Get::Float64(dst) = &mut out {
            if self.get_reals(vr, dst) {
                return Status::Ok;
            }
        }
        let var_type = out.var_type();
        for &r in vr {
            if let Err(message) = lookup::<M>(r, var_type) {
                return self.fail(call, message);
            }
        }
        let table = M::VARIABLES;
        let model = &self.model;
        match &mut out {
            Get::Float64(dst) => {
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    *slot = match table.get(r as usize).map(|v| v.access) {
                        Some(Access::Real(get, _)) => get(model),
                        _ => self.time,
                    };
                }
            }
            Get::Int32(dst) => {
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    if let Access::Integer(get, _) = table[r as usize].access {
                        *slot = get(model);
                    }
                }
            }
            Get::Boolean(dst) => {
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    if let Access::Boolean(get, _) = table[r as usize].access {
                        *slot = get(model);
                    }
                }
            }
            Get::String(dst) => {
                self.strings.clear();
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    let var = &table[r as usize];
                    if let Access::String(get, _) = var.access {
                        let Ok(text) = CString::new(get(model)) else {
                            let message = format!("{} contains a NUL character", who(var, r));
                            return self.fail(call, message);
                        };
                        *slot = text.as_ptr();
                        self.strings.push(text);
                    }
                }
            }
        }
        Status::Ok
    }

    /// [`Instance::may_set`]'s rule, also for the fast path of [`Instance::set_float64s`].
    #[inline]
    fn may_set_ok(&self, var: &Variable<M>) -> bool {
        var.variability != Variability::Constant
            && match self.state {
                State::Instantiated | State::InitializationMode => var.has_start(),
                // Only structural parameters, and this FMU has none.
                State::ConfigurationMode => false,
                _ => {
                    var.causality == Causality::Input
                        || (var.causality == Causality::Parameter
                            && var.variability == Variability::Tunable)
                }
            }
    }

    /// fmi3SetFloat64, the call a master makes every step: the checks and writes of
    /// `set_values` with the value type known, so that neither walk matches it per value.
    /// The check keeps each value's setter, so that the writes do not look the rows up again.
    /// `None`, with nothing written, for a call that `set_values` makes itself: one it refuses
    /// (it names the reason: `time` is among the refused), one that sets a tunable parameter
    /// after initialization (with its undo), and one of more than [`FAST_VALUES`] values.
    #[inline]
    fn set_float64s(&mut self, vr: &[u32], v: &[f64]) -> Option<Status> {
        if vr.len() > FAST_VALUES {
            return None;
        }
        let table = M::VARIABLES;
        let mut setters: [fn(&mut M, f64); FAST_VALUES] = [no_setter::<M>; FAST_VALUES];
        for ((&r, &x), slot) in vr.iter().zip(v).zip(&mut setters) {
            let var = table.get(r as usize)?;
            let Access::Real(_, Some(set)) = var.access else {
                return None;
            };
            // check_value's rule for a Real, and may_set's. An input takes any value (the
            // model's supervisor judges a NaN) and may be set in every state that lets
            // fmi3SetFloat64 in but configuration mode, unless it is a constant: the input is
            // asked first, so that the values of a step's call are not looked at.
            let ok = if var.causality == Causality::Input {
                var.variability != Variability::Constant && self.state != State::ConfigurationMode
            } else {
                x.is_finite()
                    && self.may_set_ok(var)
                    && !(var.causality == Causality::Parameter
                        && var.variability == Variability::Tunable
                        && self.state == State::StepMode)
            };
            if !ok {
                return None;
            }
            *slot = set;
        }
        let model = &mut self.model;
        for (set, &x) in setters.iter().zip(v) {
            set(model, x);
        }
        if matches!(self.state, State::Instantiated | State::InitializationMode) {
            self.model.refresh_outputs();
        }
        Some(Status::Ok)
    }

    /// Whether the current state lets the master set `var`.
    fn may_set(&self, var: &Variable<M>, vr: u32) -> Result<(), String> {
        if self.may_set_ok(var) {
            return Ok(());
        }
        if var.variability == Variability::Constant {
            return Err(format!("{} is a constant and cannot be set", who(var, vr)));
        }
        Err(match self.state {
            State::Instantiated | State::InitializationMode => format!(
                "{} (causality=\"{}\") has no start value; before initialization only \
                 parameters, inputs and variables with initial exact or approx can be set",
                who(var, vr),
                var.causality.xml_name(),
            ),
            State::ConfigurationMode => format!(
                "{} is not a structural parameter; in configuration mode only structural \
                 parameters can be set, and this FMU has none",
                who(var, vr)
            ),
            _ => format!(
                "{} is a {} {}; after initialization only inputs and tunable parameters can \
                 be set",
                who(var, vr),
                var.variability.xml_name(),
                var.causality.xml_name()
            ),
        })
    }

    pub(crate) fn set_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        values: Option<Set<'_>>,
    ) -> Status {
        let Some((vr, values)) = self.enter_values(call, vr, values, Set::len) else {
            return Status::Error;
        };
        if vr.is_empty() {
            return Status::Ok;
        }
        if let Set::Float64(v) = values {
            if let Some(status) = self.set_float64s(vr, v) {
                return status;
            }
        }
        let var_type = values.var_type();
        let values = match values {
            Set::Float64(v) => SetValues::Real(v),
            Set::Int32(v) => SetValues::Integer(v),
            Set::Boolean(v) => SetValues::Boolean(v),
            Set::String(v) => SetValues::String(v),
        };
        let table = M::VARIABLES;
        let mut tunable = false;
        for (i, &r) in vr.iter().enumerate() {
            let checked = lookup::<M>(r, var_type).and_then(|row| match row {
                Row::Time => Err(format!(
                    "\"{TIME_NAME}\" (vr {r}) is the independent variable and cannot be set"
                )),
                Row::Variable(var) => {
                    self.may_set(var, r)?;
                    check_value(var, r, &values, i)?;
                    Ok(var.causality == Causality::Parameter
                        && var.variability == Variability::Tunable)
                }
            });
            match checked {
                Ok(t) => tunable |= t,
                Err(message) => return self.fail(call, message),
            }
        }
        let vars = || vr.iter().map(|&r| &table[r as usize]);
        if tunable && self.state == State::StepMode {
            let mut previous = Undo::new();
            for v in vars() {
                if let Some(w) = Write::current(v, &self.model) {
                    previous.push(w);
                }
            }
            for (i, var) in vars().enumerate() {
                write(var, &values, i, &mut self.model);
            }
            if let Err(message) = self.model.validate_tunable() {
                previous.put_back(&mut self.model);
                return self.fail(call, message);
            }
        } else {
            for (i, var) in vars().enumerate() {
                write(var, &values, i, &mut self.model);
            }
        }
        if matches!(self.state, State::Instantiated | State::InitializationMode) {
            self.model.refresh_outputs();
        }
        Status::Ok
    }

    pub(crate) fn other_type(&mut self, call: Call, type_name: &str, vr: Option<&[u32]>) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(vr) = vr else {
            return self.fail(call, "valueReferences[] is NULL but nValueReferences > 0");
        };
        let Some(&first) = vr.first() else {
            return Status::Ok;
        };
        let table = M::VARIABLES;
        let what = match table.get(first as usize) {
            Some(var) => format!(
                "{} is a {} variable, not {type_name}",
                who(var, first),
                self::type_name(var.var_type())
            ),
            None if first == time_vr::<M>() => {
                format!("\"{TIME_NAME}\" (vr {first}) is a Float64 variable, not {type_name}")
            }
            None => unknown(table.len(), first),
        };
        self.fail(
            call,
            format_args!("{what}; this FMU has no {type_name} variables"),
        )
    }

    /// The inputs `vr` depends on directly, as value references, ascending.
    fn dependency_list(&self, vr: u32) -> Result<Vec<u32>, String> {
        let table = M::VARIABLES;
        let Some(var) = table.get(vr as usize) else {
            return Err(if vr == time_vr::<M>() {
                format!(
                    "\"{TIME_NAME}\" (vr {vr}) is the independent variable; it depends on nothing"
                )
            } else {
                unknown(table.len(), vr)
            });
        };
        if var.causality != Causality::Output {
            return Err(format!(
                "{} is a {}; dependencies are declared for outputs only",
                who(var, vr),
                var.causality.xml_name()
            ));
        }
        let is_input = |v: &Variable<M>| v.causality == Causality::Input;
        let mut list: Vec<u32> = match var.depends_on {
            // Not declared: on every input, which is what modelDescription.xml says by
            // leaving `dependencies` out.
            None => (0..table.len())
                .filter(|&i| is_input(&table[i]))
                .map(|i| i as u32)
                .collect(),
            Some(names) => names
                .iter()
                .filter_map(|n| table.iter().position(|v| v.name == *n && is_input(v)))
                .map(|i| i as u32)
                .collect(),
        };
        list.sort_unstable();
        list.dedup();
        Ok(list)
    }

    pub(crate) fn dependency_count(&mut self, vr: u32, out: Option<&mut usize>) -> Status {
        let call = Call::GetNumberOfVariableDependencies;
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(out) = out else {
            return self.null(call, "nDependencies");
        };
        match self.dependency_list(vr) {
            Ok(list) => {
                *out = list.len();
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    pub(crate) fn dependencies(
        &mut self,
        vr: u32,
        out: Result<Dependencies<'_>, &'static str>,
    ) -> Status {
        let call = Call::GetVariableDependencies;
        if !self.enter(call) {
            return Status::Error;
        }
        let out = match out {
            Ok(out) => out,
            Err(argument) => return self.null(call, argument),
        };
        let list = match self.dependency_list(vr) {
            Ok(list) => list,
            Err(message) => return self.fail(call, message),
        };
        if out.independents.len() != list.len() {
            return self.fail(
                call,
                format_args!(
                    "nDependencies = {} differs from the {} that \
                     fmi3GetNumberOfVariableDependencies gives for vr {vr}",
                    out.independents.len(),
                    list.len()
                ),
            );
        }
        for (i, independent) in list.into_iter().enumerate() {
            out.element_indices_of_dependent[i] = 0;
            out.independents[i] = independent;
            out.element_indices_of_independents[i] = 0;
            out.kinds[i] = fmi_sys::fmi3::fmi3Dependent;
        }
        Status::Ok
    }
}
