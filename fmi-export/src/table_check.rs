//! The checks of a model's variable table and info ([`check_variables`]): everything that would
//! make either version's modelDescription.xml invalid or the FMU inconsistent with it, found
//! all at once and reported variable by variable.

use super::model::FmuModel;
use super::variables::{Access, Causality, Initial, VarType, Variability, Variable};
use super::xml::format_real;
use std::collections::HashSet;

/// Everything [`check_variables`] found wrong with a model, in table order, each message
/// naming the variable it concerns. Shown as "{model}: {problem}; {problem}; …".
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{model}: {}", problems.join("; "))]
pub struct VariableProblems {
    pub model: &'static str,
    pub problems: Vec<String>,
}

impl VariableProblems {
    /// Whether some problem's message contains `text`.
    pub fn contains(&self, text: &str) -> bool {
        self.problems.iter().any(|p| p.contains(text))
    }
}

fn legal_variability(causality: Causality, variability: Variability) -> bool {
    use Variability::*;
    match causality {
        Causality::Parameter | Causality::CalculatedParameter => {
            matches!(variability, Fixed | Tunable)
        }
        Causality::Input => matches!(variability, Discrete | Continuous),
        Causality::Output => matches!(variability, Constant | Discrete | Continuous),
        Causality::Local => true,
        // Time is the master's; a Co-Simulation FMU exports no independent variable.
        Causality::Independent => false,
    }
}

/// FMI 2.0 table of `initial` values each causality × variability admits.
fn legal_initial<M>(var: &Variable<M>, initial: Initial) -> bool {
    use Initial::*;
    match (var.causality, var.variability) {
        (Causality::Input, _) => false,
        (Causality::Parameter, _) | (_, Variability::Constant) => initial == Exact,
        (_, Variability::Fixed | Variability::Tunable) => matches!(initial, Approx | Calculated),
        _ => true,
    }
}

fn is_c_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Everything about the table that would make modelDescription.xml invalid or the FMU
/// inconsistent with it. The model adapters' tests should assert this is `Ok`.
pub fn check_variables<M: FmuModel>() -> Result<(), VariableProblems> {
    let info = M::INFO;
    let vars = M::VARIABLES;
    let mut problems = Vec::new();
    if !is_c_identifier(info.model_identifier) {
        problems.push(format!(
            "modelIdentifier \"{}\" is not a C identifier",
            info.model_identifier
        ));
    }
    let (start, stop, step) = info.default_experiment;
    if !(start.is_finite() && stop.is_finite() && step.is_finite() && stop > start && step > 0.0) {
        problems.push(format!(
            "DefaultExperiment ({start}, {stop}, {step}) needs finite times, stop > start, step > 0"
        ));
    }
    let mut unit_names = HashSet::new();
    for unit in info.units {
        if !unit_names.insert(unit.name) {
            problems.push(format!("unit \"{}\" is defined twice", unit.name));
        }
    }
    let mut names = HashSet::new();
    for var in vars {
        let n = var.name;
        if n.is_empty() || n.contains(['\r', '\n', '\t']) {
            problems.push(format!(
                "variable name {n:?} is empty or has a control character"
            ));
        }
        if !names.insert(n) {
            problems.push(format!("variable name \"{n}\" is not unique"));
        }
        if !legal_variability(var.causality, var.variability) {
            problems.push(format!(
                "\"{n}\": causality {} with variability {} is not allowed",
                var.causality.xml_name(),
                var.variability.xml_name()
            ));
        }
        if var.var_type() != VarType::Real && var.variability == Variability::Continuous {
            problems.push(format!("\"{n}\": a non-Real variable cannot be continuous"));
        }
        if let Some(initial) = var.initial {
            if !legal_initial(var, initial) {
                problems.push(format!(
                    "\"{n}\": initial=\"{}\" is not allowed for a {} {}",
                    initial.xml_name(),
                    var.variability.xml_name(),
                    var.causality.xml_name()
                ));
            }
        }
        match (var.unit, var.var_type()) {
            (Some(u), VarType::Real) if !unit_names.contains(u) => {
                problems.push(format!(
                    "\"{n}\": unit \"{u}\" is not in the model's unit table"
                ));
            }
            (Some(_), t) if t != VarType::Real => {
                problems.push(format!("\"{n}\": only Real variables have a unit"));
            }
            _ => {}
        }
        let numeric = matches!(var.var_type(), VarType::Real | VarType::Integer);
        for bound in [var.min, var.max].into_iter().flatten() {
            if !numeric {
                problems.push(format!(
                    "\"{n}\": only Real and Integer variables have min/max"
                ));
            } else if var.var_type() == VarType::Integer
                && (bound.fract() != 0.0
                    || bound < f64::from(i32::MIN)
                    || bound > f64::from(i32::MAX))
            {
                problems.push(format!("\"{n}\": Integer bound {bound} is not an i32"));
            } else if bound.is_nan() {
                problems.push(format!("\"{n}\": a bound is NaN"));
            }
        }
        if let (Some(lo), Some(hi)) = (var.min, var.max) {
            if lo > hi {
                problems.push(format!("\"{n}\": min {lo} > max {hi}"));
            }
        }
        if let Some(deps) = var.depends_on {
            if var.causality != Causality::Output {
                problems.push(format!("\"{n}\": only outputs declare depends_on"));
            }
            for d in deps {
                let is_input = vars
                    .iter()
                    .any(|v| v.name == *d && v.causality == Causality::Input);
                if !is_input {
                    problems.push(format!(
                        "\"{n}\": depends_on names \"{d}\", which is not an input"
                    ));
                }
            }
        }
        if matches!(var.causality, Causality::Input | Causality::Parameter) && !var.settable() {
            problems.push(format!(
                "\"{n}\": causality {} needs a setter",
                var.causality.xml_name()
            ));
        }
    }
    if problems.is_empty() {
        match M::instantiate(None) {
            Ok(model) => {
                for var in vars.iter().filter(|v| v.has_start()) {
                    let value = match &var.access {
                        Access::Real(get, _) => Some(get(&model)),
                        Access::Integer(get, _) => Some(f64::from(get(&model))),
                        _ => None,
                    };
                    if let Some(v) = value {
                        check_start_range(var, v, &mut problems);
                    }
                }
            }
            Err(e) => problems.push(format!("cannot instantiate with start values: {e}")),
        }
    }
    if problems.is_empty() {
        Ok(())
    } else {
        Err(VariableProblems {
            model: info.model_identifier,
            problems,
        })
    }
}

fn check_start_range<M>(var: &Variable<M>, v: f64, problems: &mut Vec<String>) {
    if !v.is_finite() {
        problems.push(format!("\"{}\": start value {v} is not finite", var.name));
    } else if var.min.is_some_and(|lo| v < lo) || var.max.is_some_and(|hi| v > hi) {
        problems.push(format!(
            "\"{}\": start value {v} is outside [{}, {}]",
            var.name,
            var.min.map_or("-inf".to_string(), format_real),
            var.max.map_or("inf".to_string(), format_real)
        ));
    }
}
