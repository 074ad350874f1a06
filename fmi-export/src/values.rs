//! Get*/Set* for both versions: value references → the variable table → the model's getters
//! and setters, with the checks, writes and undo of `assign.rs`. What differs between the
//! versions comes from the face's [`Machine`]: its C booleans, its names of the types and of
//! the arrays, and FMI 3.0's independent variable `time`, whose value reference is the
//! table's length, one past the last row (so that every row keeps its FMI 2.0 reference).
//!
//! A set is all-or-nothing: every value reference, type, permission and value of the call is
//! checked before the first setter runs, so a refused call leaves the model as it was.

use crate::assign::{check_value, no_setter, who, write, SetValues, Undo, Write, FAST_VALUES};
use crate::instance_core::Instance;
use crate::machine::{Machine, State};
use crate::model::FmuModel;
use crate::status::Status;
use crate::variables::{Access, Causality, VarType, Variability, Variable};
use libc::c_char;
use std::ffi::CString;

/// The name and description of the independent variable FMI 3.0 adds to every model.
pub(crate) const TIME_NAME: &str = "time";
pub(crate) const TIME_DESCRIPTION: &str = "simulation time, the independent variable";

/// The value reference of `time`: one past the table's last row.
pub(crate) fn time_vr<M: FmuModel>() -> u32 {
    M::VARIABLES.len() as u32
}

/// Where a get call writes, one slot per value reference; booleans as the face's C boolean.
pub(crate) enum GetValues<'a, B> {
    Real(&'a mut [f64]),
    Integer(&'a mut [i32]),
    Boolean(&'a mut [B]),
    String(&'a mut [*const c_char]),
}

impl<B> GetValues<'_, B> {
    fn len(&self) -> usize {
        match self {
            GetValues::Real(v) => v.len(),
            GetValues::Integer(v) => v.len(),
            GetValues::Boolean(v) => v.len(),
            GetValues::String(v) => v.len(),
        }
    }

    fn var_type(&self) -> VarType {
        match self {
            GetValues::Real(_) => VarType::Real,
            GetValues::Integer(_) => VarType::Integer,
            GetValues::Boolean(_) => VarType::Boolean,
            GetValues::String(_) => VarType::String,
        }
    }
}

/// Get*/Set* of every variable type, in the C types of the face `S`: what its extern
/// functions call.
pub(crate) trait Values<S: Machine> {
    fn get_values(
        &mut self,
        call: S::Call,
        vr: Option<&[u32]>,
        out: Option<GetValues<'_, S::GetBoolean>>,
    ) -> Status;
    fn set_values(
        &mut self,
        call: S::Call,
        vr: Option<&[u32]>,
        values: Option<SetValues<'_, S::SetBoolean>>,
    ) -> Status;
}

/// A row of the table, or `time`.
enum Row<M: 'static> {
    Variable(&'static Variable<M>),
    Time,
}

// The hit is the hot path of every get and set: inlined, and the misses' messages built out
// of line (an outlined lookup returning the message's String cost more than the values' own
// reads and writes).
#[inline]
fn lookup<M, S: Machine>(
    table: &'static [Variable<M>],
    vr: u32,
    expected: VarType,
) -> Result<Row<M>, String> {
    match table.get(vr as usize) {
        Some(var) if var.var_type() == expected => Ok(Row::Variable(var)),
        found => lookup_miss::<M, S>(table.len(), found, vr, expected),
    }
}

#[cold]
#[inline(never)]
fn lookup_miss<M, S: Machine>(
    len: usize,
    found: Option<&Variable<M>>,
    vr: u32,
    expected: VarType,
) -> Result<Row<M>, String> {
    match found {
        Some(var) => Err(format!(
            "{} is a {} variable, not {}",
            who(var, vr),
            S::type_name(var.var_type()),
            S::type_name(expected)
        )),
        None if S::TIME && vr as usize == len => {
            if expected == VarType::Real {
                Ok(Row::Time)
            } else {
                Err(format!(
                    "\"{TIME_NAME}\" (vr {vr}) is a {} variable, not {}",
                    S::type_name(VarType::Real),
                    S::type_name(expected)
                ))
            }
        }
        None => Err(unknown::<S>(len, vr)),
    }
}

/// The message for a value reference past the table (and past `time`).
pub(crate) fn unknown<S: Machine>(len: usize, vr: u32) -> String {
    if S::TIME {
        format!(
            "unknown value reference {vr} (this model has value references 0 to {len}, \
             {len} being \"{TIME_NAME}\")"
        )
    } else {
        format!(
            "unknown value reference {vr} (this model has value references 0 to {})",
            len.saturating_sub(1)
        )
    }
}

impl<M: FmuModel, S: Machine> Instance<M, S> {
    /// The common checks of a getter or setter: state, NULL arrays, and one value per value
    /// reference (every variable of these FMUs is a scalar). The value references and the
    /// values, when they pass: the call's arrays are taken apart once, here. Inlined always
    /// into every get and set (written as one match and only hinted `#[inline]`, it cost the
    /// step's get and set about 10 instructions each), the refusals kept out of line.
    #[inline(always)]
    fn enter_values<'a, V>(
        &mut self,
        call: S::Call,
        vr: Option<&'a [u32]>,
        values: Option<V>,
        len: impl Fn(&V) -> usize,
    ) -> Option<(&'a [u32], V)> {
        if !self.enter(call) {
            return None;
        }
        let (Some(vr), Some(values)) = (vr, values) else {
            self.refuse_values(call, vr, None);
            return None;
        };
        if !S::ONE_COUNT && len(&values) != vr.len() {
            self.refuse_values(call, Some(vr), Some(len(&values)));
            return None;
        }
        Some((vr, values))
    }

    #[cold]
    #[inline(never)]
    fn refuse_values(&mut self, call: S::Call, vr: Option<&[u32]>, n_values: Option<usize>) {
        let Some(vr) = vr else {
            self.fail(call, S::NULL_VALUE_REFERENCES);
            return;
        };
        let Some(n) = n_values else {
            self.fail(call, S::NULL_VALUES);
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

    /// Whether the current state lets the master set `var` (FMI 2.0 §4.2.4, FMI 3.0 §3.1.4
    /// and the causality/variability tables); also the fast path's rule.
    #[inline]
    fn may_set_ok(&self, var: &Variable<M>) -> bool {
        var.variability != Variability::Constant
            && if self.configuring() {
                // Only structural parameters, and these FMUs have none.
                false
            } else if self.state.before_initialization() {
                var.has_start()
            } else {
                var.causality == Causality::Input
                    || (var.causality == Causality::Parameter
                        && var.variability == Variability::Tunable)
            }
    }

    #[inline]
    fn may_set(&self, var: &Variable<M>, vr: u32) -> Result<(), String> {
        if self.may_set_ok(var) {
            Ok(())
        } else {
            Err(self.refusal(var, vr))
        }
    }

    #[cold]
    #[inline(never)]
    fn refusal(&self, var: &Variable<M>, vr: u32) -> String {
        if var.variability == Variability::Constant {
            format!("{} is a constant and cannot be set", who(var, vr))
        } else if self.configuring() {
            format!(
                "{} is not a structural parameter; in configuration mode only structural \
                 parameters can be set, and this FMU has none",
                who(var, vr)
            )
        } else if self.state.before_initialization() {
            format!(
                "{} (causality=\"{}\", initial=\"{}\") has no start value; before \
                 initialization only parameters, inputs and variables with initial \
                 exact or approx can be set",
                who(var, vr),
                var.causality.xml_name(),
                var.effective_initial().map_or("none", |i| i.xml_name())
            )
        } else {
            format!(
                "{} is a {} {}; after initialization only inputs and tunable \
                 parameters can be set",
                who(var, vr),
                var.variability.xml_name(),
                var.causality.xml_name()
            )
        }
    }

    /// The Real (Float64) set, the call a master makes every step: the checks and writes of
    /// `set_values` with the value type known, so that neither walk matches it per value.
    /// The check keeps each value's setter, so that the writes do not look the rows up again.
    /// `None`, with nothing written, for a call that `set_values` makes itself: one it refuses
    /// (it names the reason: `time` is among the refused), one that sets a tunable parameter
    /// while stepping (with its undo), and one of more than [`FAST_VALUES`] values.
    #[inline]
    fn set_reals(&mut self, vr: &[u32], v: &[f64]) -> Option<Status> {
        if vr.len() > FAST_VALUES {
            return None;
        }
        let table = M::VARIABLES;
        // asked once: the state does not change while the values are checked
        let configuring = self.configuring();
        let mut setters: [fn(&mut M, f64); FAST_VALUES] = [no_setter::<M>; FAST_VALUES];
        for ((&r, &x), slot) in vr.iter().zip(v).zip(&mut setters) {
            let var = table.get(r as usize)?;
            let Access::Real(_, Some(set)) = var.access else {
                return None;
            };
            // check_value's rule for a Real, and may_set's. An input takes any value (the
            // model's supervisor judges a NaN) and may be set in every state that lets the
            // call in but configuration mode, unless it is a constant: the input is asked
            // first, so that the values of a step's call are not looked at.
            let ok = if var.causality == Causality::Input {
                var.variability != Variability::Constant && !configuring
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
        if self.state.before_initialization() {
            self.model.refresh_outputs();
        }
        Some(Status::Ok)
    }
}

impl<M: FmuModel, S: Machine> Values<S> for Instance<M, S> {
    fn get_values(
        &mut self,
        call: S::Call,
        vr: Option<&[u32]>,
        out: Option<GetValues<'_, S::GetBoolean>>,
    ) -> Status {
        let Some((vr, mut out)) = self.enter_values(call, vr, out, GetValues::len) else {
            return Status::Error;
        };
        if let GetValues::Real(dst) = &mut out {
            if self.get_reals(vr, dst) {
                return Status::Ok;
            }
        }
        // Everything is checked before the first value is written. The second walk indexes the
        // static table again rather than keeping the rows of the first: a lookup costs less
        // than collecting them, and collecting would allocate on every call.
        let table = M::VARIABLES;
        let var_type = out.var_type();
        for &r in vr {
            if let Err(message) = lookup::<M, S>(table, r, var_type) {
                return self.fail(call, message);
            }
        }
        let model = &self.model;
        match &mut out {
            GetValues::Real(dst) => {
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    *slot = match table.get(r as usize).map(|v| v.access) {
                        Some(Access::Real(get, _)) => get(model),
                        // the lookup let only `time` through
                        _ => self.time,
                    };
                }
            }
            GetValues::Integer(dst) => {
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    if let Access::Integer(get, _) = table[r as usize].access {
                        *slot = get(model);
                    }
                }
            }
            GetValues::Boolean(dst) => {
                for (slot, &r) in dst.iter_mut().zip(vr) {
                    if let Access::Boolean(get, _) = table[r as usize].access {
                        *slot = get(model).into();
                    }
                }
            }
            GetValues::String(dst) => {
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

    fn set_values(
        &mut self,
        call: S::Call,
        vr: Option<&[u32]>,
        values: Option<SetValues<'_, S::SetBoolean>>,
    ) -> Status {
        let Some((vr, values)) = self.enter_values(call, vr, values, SetValues::len) else {
            return Status::Error;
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
            let checked = lookup::<M, S>(table, r, var_type).and_then(|row| match row {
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
        let write_all = |model: &mut M| {
            for (i, var) in vars().enumerate() {
                write(var, &values, i, model);
            }
        };
        if tunable && self.state == State::StepMode {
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
        if self.state.before_initialization() {
            self.model.refresh_outputs();
        }
        Status::Ok
    }
}
