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

/// One checked assignment, ready to run.
enum Write<M> {
    Real(fn(&mut M, f64), f64),
    Integer(fn(&mut M, i32), i32),
    Boolean(fn(&mut M, bool), bool),
    String(fn(&mut M, &str), String),
}

impl<M> Write<M> {
    fn apply(&self, model: &mut M) {
        match self {
            Write::Real(set, v) => set(model, *v),
            Write::Integer(set, v) => set(model, *v),
            Write::Boolean(set, v) => set(model, *v),
            Write::String(set, v) => set(model, v),
        }
    }

    /// The assignment that puts the variable back to its current value.
    fn current(var: &Variable<M>, model: &M) -> Option<Write<M>> {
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
struct Undo<M> {
    inline: [Option<Write<M>>; UNDO_INLINE],
    len: usize,
    spill: Vec<Write<M>>,
}

impl<M> Undo<M> {
    fn new() -> Self {
        Undo {
            inline: [const { None }; UNDO_INLINE],
            len: 0,
            spill: Vec::new(),
        }
    }

    fn push(&mut self, w: Write<M>) {
        match self.inline.get_mut(self.len) {
            Some(slot) => {
                *slot = Some(w);
                self.len += 1;
            }
            None => self.spill.push(w),
        }
    }

    /// In reverse order, so a variable named twice in the call ends at its old value.
    fn put_back(&self, model: &mut M) {
        for w in self.spill.iter().rev() {
            w.apply(model);
        }
        for w in self.inline[..self.len].iter().rev().flatten() {
            w.apply(model);
        }
    }
}

fn who<M>(var: &Variable<M>, vr: u32) -> String {
    format!("\"{}\" (vr {vr})", var.name)
}

fn lookup<M: FmuModel>(vr: u32, expected: VarType) -> Result<&'static Variable<M>, String> {
    let table = M::variables();
    let var = table.get(vr as usize).ok_or_else(|| {
        format!(
            "unknown value reference {vr} (this model has value references 0 to {})",
            table.len().saturating_sub(1)
        )
    })?;
    if var.var_type() != expected {
        return Err(format!(
            "{} is a {} variable, not {}",
            who(var, vr),
            var.var_type().xml_name(),
            expected.xml_name()
        ));
    }
    Ok(var)
}

/// Builds the assignment for `values[i]` to `var`, refusing values the variable cannot take.
fn plan<M>(
    var: &Variable<M>,
    vr: u32,
    values: &SetValues<'_>,
    i: usize,
) -> Result<Write<M>, String> {
    let no_setter = || {
        format!(
            "{} cannot be set (the model has no setter for it)",
            who(var, vr)
        )
    };
    match (&var.access, values) {
        (Access::Real(_, set), SetValues::Real(v)) => {
            let set = set.ok_or_else(no_setter)?;
            let x = v[i];
            // Non-finite inputs go through: the model's supervisor is the one that knows what
            // a NaN measurement means. A non-finite parameter is never meaningful.
            if !x.is_finite() && var.causality != Causality::Input {
                return Err(format!("{}: value {x} is not finite", who(var, vr)));
            }
            Ok(Write::Real(set, x))
        }
        (Access::Integer(_, set), SetValues::Integer(v)) => {
            Ok(Write::Integer(set.ok_or_else(no_setter)?, v[i]))
        }
        (Access::Boolean(_, set), SetValues::Boolean(v)) => {
            let set = set.ok_or_else(no_setter)?;
            let b = match v[i] {
                b if b == fmi2False => false,
                b if b == fmi2True => true,
                other => {
                    return Err(format!(
                        "{}: {other} is not an fmi2Boolean (fmi2False = 0, fmi2True = 1)",
                        who(var, vr)
                    ))
                }
            };
            Ok(Write::Boolean(set, b))
        }
        (Access::String(_, set), SetValues::String(v)) => {
            let set = set.ok_or_else(no_setter)?;
            let text = v[i]
                .ok_or_else(|| format!("{}: value is NULL", who(var, vr)))?
                .to_str()
                .map_err(|_| format!("{}: value is not UTF-8", who(var, vr)))?;
            Ok(Write::String(set, text.to_string()))
        }
        _ => Err(format!("{} has an unexpected type", who(var, vr))),
    }
}

impl<M: FmuModel> Instance<M> {
    /// Whether the current state lets the master set `var` (FMI 2.0 §4.2.4 and the
    /// causality/variability tables).
    fn may_set(&self, var: &Variable<M>, vr: u32) -> Result<(), String> {
        if var.variability == Variability::Constant {
            return Err(format!("{} is a constant and cannot be set", who(var, vr)));
        }
        match self.state {
            FmiState::Instantiated | FmiState::InitializationMode => {
                if var.has_start() {
                    Ok(())
                } else {
                    Err(format!(
                        "{} (causality=\"{}\", initial=\"{}\") has no start value; before \
                         initialization only parameters, inputs and variables with initial \
                         exact or approx can be set",
                        who(var, vr),
                        var.causality.xml_name(),
                        var.effective_initial().map_or("none", |i| i.xml_name())
                    ))
                }
            }
            _ => {
                let tunable = var.causality == Causality::Parameter
                    && var.variability == Variability::Tunable;
                if var.causality == Causality::Input || tunable {
                    Ok(())
                } else {
                    Err(format!(
                        "{} is a {} {}; after initialization only inputs and tunable \
                         parameters can be set",
                        who(var, vr),
                        var.variability.xml_name(),
                        var.causality.xml_name()
                    ))
                }
            }
        }
    }

    pub(crate) fn get_values(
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
        // than collecting them, and collecting would allocate on every call.
        let var_type = out.var_type();
        for &r in vr {
            if let Err(message) = lookup::<M>(r, var_type) {
                return self.fail(call, message);
            }
        }
        let table = M::variables();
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

    pub(crate) fn set_values(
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
        let var_type = values.var_type();
        for (i, &r) in vr.iter().enumerate() {
            let checked = lookup::<M>(r, var_type).and_then(|var| {
                self.may_set(var, r)?;
                plan(var, r, &values, i).map(drop)
            });
            if let Err(message) = checked {
                return self.fail(call, message);
            }
        }
        let table = M::variables();
        let vars = || vr.iter().map(|&r| &table[r as usize]);
        // Every row passed `plan` above, so none is dropped here.
        let writes = || {
            vars()
                .zip(vr)
                .enumerate()
                .filter_map(|(i, (var, &r))| plan(var, r, &values, i).ok())
        };
        let tunable_change = self.state == FmiState::StepComplete
            && vars().any(|v| {
                v.causality == Causality::Parameter && v.variability == Variability::Tunable
            });
        if tunable_change {
            let mut previous = Undo::new();
            for v in vars() {
                if let Some(w) = Write::current(v, &self.model) {
                    previous.push(w);
                }
            }
            for w in writes() {
                w.apply(&mut self.model);
            }
            if let Err(message) = self.model.validate_tunable() {
                previous.put_back(&mut self.model);
                return self.fail(call, message);
            }
        } else {
            for w in writes() {
                w.apply(&mut self.model);
            }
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
