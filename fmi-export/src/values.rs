//! fmi2Get*/fmi2Set*: value references → the variable table → the model's getters and setters.
//!
//! A set is all-or-nothing: every value reference, type, permission and value of the call is
//! checked before the first setter runs, so a refused call leaves the model as it was.

use super::instance::Instance;
use super::model::FmuModel;
use super::state::{Call, FmiState};
use super::types::{fmi2Boolean, fmi2False, fmi2String, fmi2True, Fmi2Status};
use super::variables::{Access, Causality, VarType, Variability, Variable};
use std::ffi::{CStr, CString};

/// The values of an fmi2Set* call, one per value reference.
pub(crate) enum SetValues<'a> {
    Real(&'a [f64]),
    Integer(&'a [i32]),
    Boolean(&'a [fmi2Boolean]),
    String(&'a [Option<&'a CStr>]),
}

/// Where an fmi2Get* call writes, one slot per value reference.
pub(crate) enum GetValues<'a> {
    Real(&'a mut [f64]),
    Integer(&'a mut [i32]),
    Boolean(&'a mut [fmi2Boolean]),
    String(&'a mut [fmi2String]),
}

impl SetValues<'_> {
    fn var_type(&self) -> VarType {
        match self {
            SetValues::Real(_) => VarType::Real,
            SetValues::Integer(_) => VarType::Integer,
            SetValues::Boolean(_) => VarType::Boolean,
            SetValues::String(_) => VarType::String,
        }
    }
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

/// A saved assignment: the old value of a variable, to put back when a change is refused.
pub(crate) enum Write<M> {
    Real(fn(&mut M, f64), f64),
    Integer(fn(&mut M, i32), i32),
    Boolean(fn(&mut M, bool), bool),
    String(fn(&mut M, &str), String),
}

impl<M> Write<M> {
    pub(crate) fn apply(&self, model: &mut M) {
        match self {
            Write::Real(set, v) => set(model, *v),
            Write::Integer(set, v) => set(model, *v),
            Write::Boolean(set, v) => set(model, *v),
            Write::String(set, v) => set(model, v),
        }
    }

    /// The assignment that puts the variable back to its current value.
    pub(crate) fn current(var: &Variable<M>, model: &M) -> Option<Write<M>> {
        Some(match &var.access {
            Access::Real(get, Some(set)) => Write::Real(*set, get(model)),
            Access::Integer(get, Some(set)) => Write::Integer(*set, get(model)),
            Access::Boolean(get, Some(set)) => Write::Boolean(*set, get(model)),
            Access::String(get, Some(set)) => Write::String(*set, get(model).to_string()),
            _ => return None,
        })
    }
}

/// How many old values a tunable change keeps on the stack; calls naming more variables spill
/// the rest to the heap.
const UNDO_INLINE: usize = 16;

/// The values a tunable change overwrites, to put back if the model refuses the change.
/// Kept on the stack so that a clinician's change during a run does not allocate either.
pub(crate) struct Undo<M> {
    inline: [Option<Write<M>>; UNDO_INLINE],
    len: usize,
    spill: Vec<Write<M>>,
}

impl<M> Undo<M> {
    pub(crate) fn new() -> Self {
        Undo {
            inline: [const { None }; UNDO_INLINE],
            len: 0,
            spill: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, w: Write<M>) {
        match self.inline.get_mut(self.len) {
            Some(slot) => {
                *slot = Some(w);
                self.len += 1;
            }
            None => self.spill.push(w),
        }
    }

    /// In reverse order, so a variable named twice in the call ends at its old value.
    pub(crate) fn put_back(&self, model: &mut M) {
        for w in self.spill.iter().rev() {
            w.apply(model);
        }
        for w in self.inline[..self.len].iter().rev().flatten() {
            w.apply(model);
        }
    }
}

pub(crate) fn who<M>(var: &Variable<M>, vr: u32) -> String {
    format!("\"{}\" (vr {vr})", var.name)
}

// The checks below run for every value of every call, so they are inlined into the call's
// loop and everything that builds a message is kept out of line: the refusal is the rare
// path.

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

/// Refuses a value `values[i]` that `var` cannot take.
#[inline]
pub(crate) fn check_value<M>(
    var: &Variable<M>,
    vr: u32,
    values: &SetValues<'_>,
    i: usize,
) -> Result<(), String> {
    let ok = match (&var.access, values) {
        // Non-finite inputs go through: the model's supervisor is the one that knows what a
        // NaN measurement means. A non-finite parameter is never meaningful.
        (Access::Real(_, Some(_)), SetValues::Real(v)) => {
            v[i].is_finite() || var.causality == Causality::Input
        }
        (Access::Integer(_, Some(_)), SetValues::Integer(_)) => true,
        (Access::Boolean(_, Some(_)), SetValues::Boolean(v)) => {
            v[i] == fmi2False || v[i] == fmi2True
        }
        (Access::String(_, Some(_)), SetValues::String(v)) => {
            matches!(v[i].map(CStr::to_str), Some(Ok(_)))
        }
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        Err(value_error(var, vr, values, i))
    }
}

#[cold]
#[inline(never)]
fn value_error<M>(var: &Variable<M>, vr: u32, values: &SetValues<'_>, i: usize) -> String {
    if var.var_type() != values.var_type() {
        return format!("{} has an unexpected type", who(var, vr));
    }
    if !var.settable() {
        return format!(
            "{} cannot be set (the model has no setter for it)",
            who(var, vr)
        );
    }
    match values {
        SetValues::Real(v) => format!("{}: value {} is not finite", who(var, vr), v[i]),
        SetValues::Boolean(v) => format!(
            "{}: {} is not an fmi2Boolean (fmi2False = 0, fmi2True = 1)",
            who(var, vr),
            v[i]
        ),
        SetValues::String(v) if v[i].is_none() => format!("{}: value is NULL", who(var, vr)),
        SetValues::String(_) => format!("{}: value is not UTF-8", who(var, vr)),
        // Every Integer a variable with a setter is given is accepted.
        SetValues::Integer(_) => format!("{} refused the value", who(var, vr)),
    }
}

/// Writes `values[i]` to `var`, which `check_value` accepted: nothing is checked again.
pub(crate) fn write<M>(var: &Variable<M>, values: &SetValues<'_>, i: usize, model: &mut M) {
    match (&var.access, values) {
        (Access::Real(_, Some(set)), SetValues::Real(v)) => set(model, v[i]),
        (Access::Integer(_, Some(set)), SetValues::Integer(v)) => set(model, v[i]),
        (Access::Boolean(_, Some(set)), SetValues::Boolean(v)) => set(model, v[i] == fmi2True),
        (Access::String(_, Some(set)), SetValues::String(v)) => {
            if let Some(Ok(text)) = v[i].map(CStr::to_str) {
                set(model, text);
            }
        }
        _ => {}
    }
}

/// fmi2Get*/fmi2Set*, for every variable type: what the extern functions call.
pub(crate) trait Values {
    fn get_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        out: Option<GetValues<'_>>,
    ) -> Fmi2Status;
    fn set_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        values: Option<SetValues<'_>>,
    ) -> Fmi2Status;
}

impl<M: FmuModel> Instance<M> {
    /// Whether the current state lets the master set `var` (FMI 2.0 §4.2.4 and the
    /// causality/variability tables).
    #[inline]
    fn may_set(&self, var: &Variable<M>, vr: u32) -> Result<(), String> {
        let ok = var.variability != Variability::Constant
            && match self.state {
                FmiState::Instantiated | FmiState::InitializationMode => var.has_start(),
                _ => {
                    var.causality == Causality::Input
                        || (var.causality == Causality::Parameter
                            && var.variability == Variability::Tunable)
                }
            };
        if ok {
            Ok(())
        } else {
            Err(self.refusal(var, vr))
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

impl<M: FmuModel> Values for Instance<M> {
    fn get_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        out: Option<GetValues<'_>>,
    ) -> Fmi2Status {
        if !self.enter(call) {
            return Fmi2Status::Error;
        }
        let Some(vr) = vr else {
            return self.fail(call, "vr[] is NULL but nvr > 0");
        };
        let Some(mut out) = out else {
            return self.fail(call, "value[] is NULL but nvr > 0");
        };
        if vr.is_empty() {
            return Fmi2Status::Ok;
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
        Fmi2Status::Ok
    }

    fn set_values(
        &mut self,
        call: Call,
        vr: Option<&[u32]>,
        values: Option<SetValues<'_>>,
    ) -> Fmi2Status {
        if !self.enter(call) {
            return Fmi2Status::Error;
        }
        let Some(vr) = vr else {
            return self.fail(call, "vr[] is NULL but nvr > 0");
        };
        let Some(values) = values else {
            return self.fail(call, "value[] is NULL but nvr > 0");
        };
        if vr.is_empty() {
            return Fmi2Status::Ok;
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
        Fmi2Status::Ok
    }
}
