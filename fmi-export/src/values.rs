//! fmi2Get*/fmi2Set*: value references → the variable table → the model's getters and setters,
//! with the checks, writes and undo of `assign.rs`.
//!
//! A set is all-or-nothing: every value reference, type, permission and value of the call is
//! checked before the first setter runs, so a refused call leaves the model as it was.

use super::assign::{
    check_value, no_setter, who, write, CBoolean, SetValues, Undo, Write, FAST_VALUES,
};
use super::instance::Instance;
use super::model::FmuModel;
use super::state_machine::{Call, FmiState};
use super::status::Status;
use super::types::{fmi2Boolean, fmi2False, fmi2String, fmi2True};
use super::variables::{Access, Causality, VarType, Variability, Variable};
use std::ffi::CString;

/// The values of an fmi2Set* call.
pub(crate) type Fmi2SetValues<'a> = SetValues<'a, fmi2Boolean>;

impl CBoolean for fmi2Boolean {
    fn truth(self) -> Option<bool> {
        if self == fmi2True {
            Some(true)
        } else if self == fmi2False {
            Some(false)
        } else {
            None
        }
    }

    fn refusal(self) -> String {
        format!("{self} is not an fmi2Boolean (fmi2False = 0, fmi2True = 1)")
    }
}

/// Where an fmi2Get* call writes, one slot per value reference.
pub(crate) enum GetValues<'a> {
    Real(&'a mut [f64]),
    Integer(&'a mut [i32]),
    Boolean(&'a mut [fmi2Boolean]),
    String(&'a mut [fmi2String]),
}

impl GetValues<'_> {
    fn var_type(&self) -> VarType {
        match self {
            GetValues::Real(_) => VarType::Real,
            GetValues::Integer(_) => VarType::Integer,
            GetValues::Boolean(_) => VarType::Boolean,
            GetValues::String(_) => VarType::String,
        }
    }
}

// As in `assign.rs`: the lookup is inlined into the call's loop, its message built out of
// line.

#[inline]
fn lookup<M>(
    table: &'static [Variable<M>],
    vr: u32,
    expected: VarType,
) -> Result<&'static Variable<M>, String> {
    match table.get(vr as usize) {
        Some(var) if var.var_type() == expected => Ok(var),
        found => Err(lookup_error(table, found, vr, expected)),
    }
}

#[cold]
#[inline(never)]
fn lookup_error<M>(
    table: &[Variable<M>],
    found: Option<&Variable<M>>,
    vr: u32,
    expected: VarType,
) -> String {
    match found {
        None => format!(
            "unknown value reference {vr} (this model has value references 0 to {})",
            table.len().saturating_sub(1)
        ),
        Some(var) => format!(
            "{} is a {} variable, not {}",
            who(var, vr),
            var.var_type().xml_name(),
            expected.xml_name()
        ),
    }
}

/// fmi2Get*/fmi2Set*, for every variable type: what the extern functions call.
pub(crate) trait Values {
    fn get_values(&mut self, call: Call, vr: Option<&[u32]>, out: Option<GetValues<'_>>) -> Status;
    fn set_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        values: Option<Fmi2SetValues<'_>>,
    ) -> Status;
}

impl<M: FmuModel> Instance<M> {
    /// Whether the current state lets the master set `var` (FMI 2.0 §4.2.4 and the
    /// causality/variability tables).
    #[inline]
    fn may_set(&self, var: &Variable<M>, vr: u32) -> Result<(), String> {
        if self.may_set_ok(var) {
            Ok(())
        } else {
            Err(self.refusal(var, vr))
        }
    }

    /// [`Instance::may_set`]'s rule.
    #[inline]
    fn may_set_ok(&self, var: &Variable<M>) -> bool {
        var.variability != Variability::Constant
            && match self.state {
                FmiState::Instantiated | FmiState::InitializationMode => var.has_start(),
                _ => {
                    var.causality == Causality::Input
                        || (var.causality == Causality::Parameter
                            && var.variability == Variability::Tunable)
                }
            }
    }

    #[cold]
    #[inline(never)]
    fn refusal(&self, var: &Variable<M>, vr: u32) -> String {
        if var.variability == Variability::Constant {
            return format!("{} is a constant and cannot be set", who(var, vr));
        }
        match self.state {
            FmiState::Instantiated | FmiState::InitializationMode => format!(
                "{} (causality=\"{}\", initial=\"{}\") has no start value; before \
                 initialization only parameters, inputs and variables with initial \
                 exact or approx can be set",
                who(var, vr),
                var.causality.xml_name(),
                var.effective_initial().map_or("none", |i| i.xml_name())
            ),
            _ => format!(
                "{} is a {} {}; after initialization only inputs and tunable \
                 parameters can be set",
                who(var, vr),
                var.variability.xml_name(),
                var.causality.xml_name()
            ),
        }
    }
}

impl<M: FmuModel> Instance<M> {
    /// fmi2SetReal, the call a master makes every step: the checks and writes of
    /// `set_values` with the value type known, so that neither walk matches it per value.
    /// The check keeps each value's setter, so that the writes do not look the rows up again.
    /// `None`, with nothing written, for a call that `set_values` makes itself: one it refuses
    /// (it names the reason), one that sets a tunable parameter after initialization (with
    /// its undo), and one of more than [`FAST_VALUES`] values.
    #[inline]
    fn set_reals(&mut self, vr: &[u32], v: &[f64]) -> Option<Status> {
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
            // fmi2SetReal in, unless it is a constant: the input is asked first, so that the
            // values of a step's call are not looked at.
            let ok = if var.causality == Causality::Input {
                var.variability != Variability::Constant
            } else {
                x.is_finite()
                    && self.may_set_ok(var)
                    && !(var.causality == Causality::Parameter
                        && var.variability == Variability::Tunable
                        && self.state == FmiState::StepComplete)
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
        if matches!(
            self.state,
            FmiState::Instantiated | FmiState::InitializationMode
        ) {
            self.model.refresh_outputs();
        }
        Some(Status::Ok)
    }
}

impl<M: FmuModel> Values for Instance<M> {
    fn get_values(&mut self, call: Call, vr: Option<&[u32]>, out: Option<GetValues<'_>>) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(vr) = vr else {
            return self.fail(call, "vr[] is NULL but nvr > 0");
        };
        let Some(mut out) = out else {
            return self.fail(call, "value[] is NULL but nvr > 0");
        };
        if vr.is_empty() {
            return Status::Ok;
        }
        if let GetValues::Real(dst) = &mut out {
            if self.get_reals(vr, dst) {
                return Status::Ok;
            }
        }
        // Everything is checked before the first value is written. The second walk indexes the
        // static table again rather than keeping the rows of the first: a lookup costs less
        // than collecting them, and collecting would allocate on every call. The table is
        // fetched once per call, since it sits behind an atomic pointer.
        let table = M::VARIABLES;
        let var_type = out.var_type();
        for &r in vr {
            if let Err(message) = lookup(table, r, var_type) {
                return self.fail(call, message);
            }
        }
        let vars = vr.iter().map(|&r| &table[r as usize]);
        let model = &self.model;
        match &mut out {
            GetValues::Real(dst) => {
                for (slot, var) in dst.iter_mut().zip(vars) {
                    if let Access::Real(get, _) = var.access {
                        *slot = get(model);
                    }
                }
            }
            GetValues::Integer(dst) => {
                for (slot, var) in dst.iter_mut().zip(vars) {
                    if let Access::Integer(get, _) = var.access {
                        *slot = get(model);
                    }
                }
            }
            GetValues::Boolean(dst) => {
                for (slot, var) in dst.iter_mut().zip(vars) {
                    if let Access::Boolean(get, _) = var.access {
                        *slot = if get(model) { fmi2True } else { fmi2False };
                    }
                }
            }
            GetValues::String(dst) => {
                self.strings.clear();
                for (i, (slot, var)) in dst.iter_mut().zip(vars).enumerate() {
                    if let Access::String(get, _) = var.access {
                        let Ok(text) = CString::new(get(model)) else {
                            let message = format!("{} contains a NUL character", who(var, vr[i]));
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

    fn set_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        values: Option<Fmi2SetValues<'_>>,
    ) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(vr) = vr else {
            return self.fail(call, "vr[] is NULL but nvr > 0");
        };
        let Some(values) = values else {
            return self.fail(call, "value[] is NULL but nvr > 0");
        };
        if vr.is_empty() {
            return Status::Ok;
        }
        if let SetValues::Real(v) = values {
            if let Some(status) = self.set_reals(vr, v) {
                return status;
            }
        }
        // As in `get_values`: check every row, then walk the call again to write, so that no
        // list of rows or writes is allocated per call.
        let table = M::VARIABLES;
        let var_type = values.var_type();
        let mut tunable = false;
        for (i, &r) in vr.iter().enumerate() {
            let checked =
                lookup(table, r, var_type).and_then(|var| {
                    self.may_set(var, r)?;
                    check_value(var, r, &values, i)?;
                    Ok(var.causality == Causality::Parameter
                        && var.variability == Variability::Tunable)
                });
            match checked {
                Ok(t) => tunable |= t,
                Err(message) => return self.fail(call, message),
            }
        }
        let vars = || vr.iter().map(|&r| &table[r as usize]);
        let write_all = |model: &mut M| {
            for (i, var) in vars().enumerate() {
                write(var, &values, i, model);
            }
        };
        if tunable && self.state == FmiState::StepComplete {
            let mut previous = Undo::new();
            for v in vars() {
                if let Some(w) = Write::current(v, &self.model) {
                    previous.push(w);
                }
            }
            write_all(&mut self.model);
            if let Err(message) = self.model.validate_tunable() {
                previous.put_back(&mut self.model);
                return self.fail(call, message);
            }
        } else {
            write_all(&mut self.model);
        }
        if matches!(
            self.state,
            FmiState::Instantiated | FmiState::InitializationMode
        ) {
            self.model.refresh_outputs();
        }
        Status::Ok
    }
}
