//! The all-or-nothing set both faces share: every value reference, type, permission and value
//! of a call is checked before the first setter runs, so a refused call leaves the model as it
//! was; a tunable change the model refuses is put back from its [`Undo`].

use super::variables::{Access, Causality, VarType, Variable};
use std::ffi::CStr;

/// The values of a set call, one per value reference, in the face's C types; booleans as the
/// face's C boolean.
pub(crate) enum SetValues<'a, B> {
    Real(&'a [f64]),
    Integer(&'a [i32]),
    Boolean(&'a [B]),
    String(&'a [Option<&'a CStr>]),
}

/// A C boolean as a face receives it.
pub(crate) trait CBoolean: Copy {
    /// Its truth, or `None` for a value the face's standard does not define.
    fn truth(self) -> Option<bool>;
    /// Why a value without a truth is refused.
    fn refusal(self) -> String;
}

impl<B> SetValues<'_, B> {
    pub(crate) fn len(&self) -> usize {
        match self {
            SetValues::Real(v) => v.len(),
            SetValues::Integer(v) => v.len(),
            SetValues::Boolean(v) => v.len(),
            SetValues::String(v) => v.len(),
        }
    }

    pub(crate) fn var_type(&self) -> VarType {
        match self {
            SetValues::Real(_) => VarType::Real,
            SetValues::Integer(_) => VarType::Integer,
            SetValues::Boolean(_) => VarType::Boolean,
            SetValues::String(_) => VarType::String,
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

/// How many values the fast paths of a Real (Float64) get and set take in one call: what a
/// master exchanges every step fits (the controller's six inputs and six outputs). A longer
/// call goes the general way, with the same checks.
pub(crate) const FAST_VALUES: usize = 8;

/// The setter of a slot a fast set leaves unused: never called.
pub(crate) fn no_setter<M>(_: &mut M, _: f64) {}

/// The getter of a slot a fast get leaves unused: never called.
pub(crate) fn no_getter<M>(_: &M) -> f64 {
    0.0
}

pub(crate) fn who<M>(var: &Variable<M>, vr: u32) -> String {
    format!("\"{}\" (vr {vr})", var.name)
}

// The checks below run for every value of every call, so they are inlined into the call's
// loop and everything that builds a message is kept out of line: the refusal is the rare
// path.

/// Refuses a value `values[i]` that `var` cannot take.
#[inline]
pub(crate) fn check_value<M, B: CBoolean>(
    var: &Variable<M>,
    vr: u32,
    values: &SetValues<'_, B>,
    i: usize,
) -> Result<(), String> {
    let ok = match (&var.access, values) {
        // Non-finite inputs go through: the model's supervisor is the one that knows what a
        // NaN measurement means. A non-finite parameter is never meaningful.
        (Access::Real(_, Some(_)), SetValues::Real(v)) => {
            v[i].is_finite() || var.causality == Causality::Input
        }
        (Access::Integer(_, Some(_)), SetValues::Integer(_)) => true,
        (Access::Boolean(_, Some(_)), SetValues::Boolean(v)) => v[i].truth().is_some(),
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
fn value_error<M, B: CBoolean>(
    var: &Variable<M>,
    vr: u32,
    values: &SetValues<'_, B>,
    i: usize,
) -> String {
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
        SetValues::Boolean(v) => format!("{}: {}", who(var, vr), v[i].refusal()),
        SetValues::String(v) if v[i].is_none() => format!("{}: value is NULL", who(var, vr)),
        SetValues::String(_) => format!("{}: value is not UTF-8", who(var, vr)),
        // Every Integer a variable with a setter is given is accepted.
        SetValues::Integer(_) => format!("{} refused the value", who(var, vr)),
    }
}

/// Writes `values[i]` to `var`, which `check_value` accepted: nothing is checked again.
pub(crate) fn write<M, B: CBoolean>(
    var: &Variable<M>,
    values: &SetValues<'_, B>,
    i: usize,
    model: &mut M,
) {
    match (&var.access, values) {
        (Access::Real(_, Some(set)), SetValues::Real(v)) => set(model, v[i]),
        (Access::Integer(_, Some(set)), SetValues::Integer(v)) => set(model, v[i]),
        (Access::Boolean(_, Some(set)), SetValues::Boolean(v)) => {
            set(model, v[i].truth() == Some(true))
        }
        (Access::String(_, Some(set)), SetValues::String(v)) => {
            if let Some(Ok(text)) = v[i].map(CStr::to_str) {
                set(model, text);
            }
        }
        _ => {}
    }
}
