//! The variable table: one entry per FMI variable, holding both what modelDescription.xml says
//! about it and how the model reads and writes it. It is the single source of truth — the XML
//! writer and the get/set dispatch of the export layer both read it.

pub use fmi_sys::{Causality, Initial, VarType, Variability};

/// How the model reads and writes one variable. The setter is `None` for variables that can
/// never be set (outputs, calculated parameters).
pub enum Access<M> {
    Real(fn(&M) -> f64, Option<fn(&mut M, f64)>),
    Integer(fn(&M) -> i32, Option<fn(&mut M, i32)>),
    Boolean(fn(&M) -> bool, Option<fn(&mut M, bool)>),
    String(fn(&M) -> &str, Option<fn(&mut M, &str)>),
}

/// One row of the table. The value reference is the row's index, so lookups are O(1).
pub struct Variable<M> {
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    /// Unit name; it must appear in the model's unit table.
    pub unit: Option<&'static str>,
    pub description: &'static str,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// For outputs: the names of the inputs this output depends on directly within a step
    /// (`ModelStructure/Outputs/Unknown@dependencies`). `None` means "not declared" (depends on
    /// everything); `Some(&[])` means "on no input directly".
    pub depends_on: Option<&'static [&'static str]>,
    pub access: Access<M>,
}

impl<M> Clone for Variable<M> {
    fn clone(&self) -> Self {
        *self
    }
}

// Every field is plain data or a function pointer, whatever `M` is.
impl<M> Copy for Variable<M> {}

impl<M> Clone for Access<M> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<M> Copy for Access<M> {}

impl<M> Variable<M> {
    pub const fn var_type(&self) -> VarType {
        match self.access {
            Access::Real(..) => VarType::Real,
            Access::Integer(..) => VarType::Integer,
            Access::Boolean(..) => VarType::Boolean,
            Access::String(..) => VarType::String,
        }
    }

    /// May this variable be set at all (before initialization)?
    pub fn settable(&self) -> bool {
        match &self.access {
            Access::Real(_, s) => s.is_some(),
            Access::Integer(_, s) => s.is_some(),
            Access::Boolean(_, s) => s.is_some(),
            Access::String(_, s) => s.is_some(),
        }
    }
}

/// A unit of `UnitDefinitions`: its name and SI base-unit exponents
/// (kg, m, s, A, K, mol, cd, rad), with an optional factor.
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
}

/// A log category of `LogCategories`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogCategory {
    Events,
    StatusWarning,
    StatusError,
    StatusFatal,
    All,
}

impl LogCategory {
    pub const ALL: [LogCategory; 5] = [
        LogCategory::Events,
        LogCategory::StatusWarning,
        LogCategory::StatusError,
        LogCategory::StatusFatal,
        LogCategory::All,
    ];

    pub fn name(self) -> &'static str {
        match self {
            LogCategory::Events => "logEvents",
            LogCategory::StatusWarning => "logStatusWarning",
            LogCategory::StatusError => "logStatusError",
            LogCategory::StatusFatal => "logStatusFatal",
            LogCategory::All => "logAll",
        }
    }

    /// The category's description in modelDescription.xml; `events` is the model's
    /// ([`ModelInfo::events`](crate::model::ModelInfo::events)).
    pub fn description(self, events: &'static str) -> &'static str {
        match self {
            LogCategory::Events => events,
            LogCategory::StatusWarning => "calls answered with a warning",
            LogCategory::StatusError => "calls answered with an error",
            LogCategory::StatusFatal => "calls answered with a fatal error",
            LogCategory::All => "every log line, including call traces",
        }
    }
}

impl<M> Variable<M> {
    /// `initial` as FMI 2.0 defines it when the attribute is left out (the default column of
    /// the causality × variability table); `None` for inputs, which have no `initial`.
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        match (self.causality, self.variability) {
            (Causality::Input, _) => None,
            (Causality::Parameter, _) => Some(Initial::Exact),
            (_, Variability::Constant) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    /// The positions in `vars` (the variable's table) of the inputs it lists in `depends_on`,
    /// ascending and once each, as the standards order them; `None` when it lists none.
    pub(crate) fn depends_on_inputs(&self, vars: &[Variable<M>]) -> Option<Vec<usize>> {
        let mut positions: Vec<usize> = self
            .depends_on?
            .iter()
            .filter_map(|n| {
                vars.iter()
                    .position(|v| v.name == *n && v.causality == Causality::Input)
            })
            .collect();
        positions.sort_unstable();
        positions.dedup();
        Some(positions)
    }

    /// Does the variable carry a start value (`start` in the XML, settable before
    /// initialization)? Inputs always do; otherwise `initial` exact or approx.
    pub fn has_start(&self) -> bool {
        self.causality == Causality::Input
            || matches!(
                self.effective_initial(),
                Some(Initial::Exact | Initial::Approx)
            )
    }
}
