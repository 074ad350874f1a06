//! modelDescription.xml, written from `M::INFO` and `M::VARIABLES` only — the same table
//! the get/set dispatch uses, so the XML cannot drift from the code. Output is deterministic
//! (no timestamp, fixed attribute order) so that rebuilding gives byte-identical archives.

use super::hash::Fnv1a;
use super::model::{FmuModel, ModelError, ModelInfo};
use super::variables::{Access, Causality, Initial, LogCategory, VarType, Variability, Variable};
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::name::QName;
use quick_xml::Writer;
use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt;

pub use super::documentation::documentation_html;

/// One thing wrong with a model's table or info: the variable it concerns (none for the
/// model as a whole) and what is wrong, as [`check_variables`] reports it.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    pub variable: Option<&'static str>,
    pub message: String,
}

/// Everything [`check_variables`] found wrong with a model, in table order. Shown as
/// "{model}: {problem}; {problem}; …".
#[derive(Debug, Clone, PartialEq)]
pub struct VariableProblems {
    pub model: &'static str,
    pub problems: Vec<Problem>,
}

impl VariableProblems {
    /// Whether some problem's message contains `text`.
    pub fn contains(&self, text: &str) -> bool {
        self.problems.iter().any(|p| p.message.contains(text))
    }

    /// The problems that concern `variable`.
    pub fn of(&self, variable: &str) -> impl Iterator<Item = &Problem> + '_ {
        let variable = variable.to_string();
        self.problems
            .iter()
            .filter(move |p| p.variable == Some(variable.as_str()))
    }
}

impl fmt::Display for VariableProblems {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: ", self.model)?;
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                f.write_str("; ")?;
            }
            f.write_str(&p.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for VariableProblems {}

/// Why modelDescription.xml (or the start values it holds) cannot be written.
#[derive(Debug, Clone, PartialEq)]
pub enum DescribeError {
    /// The table fails [`check_variables`].
    Variables(VariableProblems),
    /// The model does not instantiate, so its start values cannot be read.
    Instantiate {
        model: &'static str,
        error: ModelError,
    },
    /// The XML could not be written (the writer's or the text's problem, said in `message`).
    Xml { message: String },
}

impl fmt::Display for DescribeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DescribeError::Variables(p) => write!(f, "{p}"),
            DescribeError::Instantiate { model, error } => {
                write!(
                    f,
                    "cannot instantiate {model} to read start values: {error}"
                )
            }
            DescribeError::Xml { message } => f.write_str(message),
        }
    }
}

impl std::error::Error for DescribeError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            DescribeError::Variables(p) => Some(p),
            DescribeError::Instantiate { error, .. } => Some(error),
            DescribeError::Xml { .. } => None,
        }
    }
}

impl From<VariableProblems> for DescribeError {
    fn from(p: VariableProblems) -> DescribeError {
        DescribeError::Variables(p)
    }
}

/// The problems found so far, each said of the variable being checked (`variable`).
#[derive(Default)]
struct Collector {
    variable: Option<&'static str>,
    list: Vec<Problem>,
}

impl Collector {
    fn push(&mut self, message: String) {
        self.list.push(Problem {
            variable: self.variable,
            message,
        });
    }

    fn is_empty(&self) -> bool {
        self.list.is_empty()
    }
}

/// The model's GUID: [`FmuModel::GUID`], computed when the crate is compiled.
pub fn guid<M: FmuModel>() -> &'static str {
    // A constant's address is 'static: no cache, no allocation, nothing to free at unload.
    let guid: &'static Guid = &M::GUID;
    guid.as_str()
}

/// A GUID derived from the generating product's name ([`ModelInfo::generation_tool`]) and a
/// model's interface: the model identifier and every variable's name, type, causality,
/// variability, initial and unit, in value-reference order. Changing any of them changes the
/// GUID, so an importer holding an old modelDescription.xml is refused at
/// fmi2Instantiate instead of exchanging values with the wrong variables; start values,
/// ranges and descriptions do not count, so they may change freely.
///
/// Formatted as an RFC 9562 version-8 (custom) UUID in braces, 38 ASCII characters.
pub struct Guid([u8; 38]);

impl Guid {
    /// Computed at compile time (`FmuModel::GUID` is a constant).
    pub const fn of<M>(
        generation_tool: &str,
        model_identifier: &str,
        variables: &[Variable<M>],
    ) -> Guid {
        // FNV-1a takes its bytes one at a time, so the tool's name followed by the suffix
        // hashes exactly like the one tag "{generation_tool} GUID, high half" would.
        let mut halves = [
            Fnv1a::with_tag(generation_tool.as_bytes()),
            Fnv1a::with_tag(generation_tool.as_bytes()),
        ];
        halves[0].write(b" GUID, high half");
        halves[1].write(b" GUID, low half");
        let mut k = 0;
        while k < 2 {
            let h = &mut halves[k];
            h.field(model_identifier.as_bytes());
            let mut i = 0;
            while i < variables.len() {
                let var = &variables[i];
                h.field(var.name.as_bytes());
                h.field(var.var_type().xml_name().as_bytes());
                h.field(var.causality.xml_name().as_bytes());
                h.field(var.variability.xml_name().as_bytes());
                h.field(match var.initial {
                    Some(initial) => initial.xml_name().as_bytes(),
                    None => b"",
                });
                h.field(match var.unit {
                    Some(unit) => unit.as_bytes(),
                    None => b"",
                });
                i += 1;
            }
            k += 1;
        }
        let hi = halves[0].finish().to_be_bytes();
        let lo = halves[1].finish().to_be_bytes();
        let mut b = [0u8; 16];
        let mut i = 0;
        while i < 8 {
            b[i] = hi[i];
            b[8 + i] = lo[i];
            i += 1;
        }
        b[6] = (b[6] & 0x0f) | 0x80;
        b[8] = (b[8] & 0x3f) | 0x80;
        const HEX: &[u8; 16] = b"0123456789abcdef";
        let mut text = [0u8; 38];
        text[0] = b'{';
        text[37] = b'}';
        let mut at = 1;
        let mut i = 0;
        while i < 16 {
            if matches!(i, 4 | 6 | 8 | 10) {
                text[at] = b'-';
                at += 1;
            }
            text[at] = HEX[(b[i] >> 4) as usize];
            text[at + 1] = HEX[(b[i] & 0x0f) as usize];
            at += 2;
            i += 1;
        }
        Guid(text)
    }

    pub fn as_str(&self) -> &str {
        // Only ASCII is ever written into it.
        std::str::from_utf8(&self.0).unwrap_or("{}")
    }
}

/// A Real as the shortest decimal that parses back to the same `f64`, in a form xs:double
/// accepts (Rust never writes an exponent with `{}`, so very large or small magnitudes use
/// `{:e}`, which is just as exact).
pub(crate) fn format_real(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// The start value of every variable that has one (`Variable::has_start`), as the XML writes
/// it, read from the getters of a freshly instantiated model.
pub(crate) fn start_values<M: FmuModel>() -> Result<Vec<Option<String>>, DescribeError> {
    let model = M::instantiate(None).map_err(|error| DescribeError::Instantiate {
        model: M::INFO.model_identifier,
        error,
    })?;
    Ok(M::VARIABLES
        .iter()
        .map(|var| {
            var.has_start().then(|| match &var.access {
                Access::Real(get, _) => format_real(get(&model)),
                Access::Integer(get, _) => get(&model).to_string(),
                Access::Boolean(get, _) => get(&model).to_string(),
                Access::String(get, _) => get(&model).to_string(),
            })
        })
        .collect())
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
    let mut problems = Collector::default();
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
        problems.variable = Some(n);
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
    problems.variable = None;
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
            problems: problems.list,
        })
    }
}

fn check_start_range<M>(var: &Variable<M>, v: f64, problems: &mut Collector) {
    problems.variable = Some(var.name);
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

/// An attribute whose value survives a parse exactly: beyond quick-xml's escaping of
/// `& < > ' "`, whitespace controls become character references, which XML attribute-value
/// normalization would otherwise turn into spaces.
fn attribute<'a>(key: &'a str, value: &str) -> Attribute<'a> {
    let escaped = quick_xml::escape::escape(value)
        .replace('\n', "&#10;")
        .replace('\r', "&#13;")
        .replace('\t', "&#9;");
    Attribute {
        key: QName(key.as_bytes()),
        value: Cow::Owned(escaped.into_bytes()),
    }
}

fn element<'a>(name: &'a str, attributes: &[(&'a str, String)]) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    for (k, v) in attributes {
        e.push_attribute(attribute(k, v));
    }
    e
}

pub(crate) fn flag(b: bool) -> String {
    b.to_string()
}

pub(crate) struct Xml(pub(crate) Writer<Vec<u8>>);

impl Xml {
    pub(crate) fn event(&mut self, e: Event<'_>) -> Result<(), DescribeError> {
        self.0.write_event(e).map_err(|e| DescribeError::Xml {
            message: format!("writing modelDescription.xml: {e}"),
        })
    }

    pub(crate) fn empty(
        &mut self,
        name: &str,
        attributes: &[(&str, String)],
    ) -> Result<(), DescribeError> {
        self.event(Event::Empty(element(name, attributes)))
    }

    pub(crate) fn open(
        &mut self,
        name: &str,
        attributes: &[(&str, String)],
    ) -> Result<(), DescribeError> {
        self.event(Event::Start(element(name, attributes)))
    }

    pub(crate) fn close(&mut self, name: &str) -> Result<(), DescribeError> {
        self.event(Event::End(BytesEnd::new(name)))
    }
}

/// The 1-based `ModelVariables` indices of the inputs an output depends on, ascending (the
/// order the standard requires).
fn dependency_indices<M>(vars: &[Variable<M>], names: &[&str]) -> Vec<usize> {
    let mut indices: Vec<usize> = names
        .iter()
        .filter_map(|n| {
            vars.iter()
                .position(|v| v.name == *n && v.causality == Causality::Input)
        })
        .map(|i| i + 1)
        .collect();
    indices.sort_unstable();
    indices.dedup();
    indices
}

/// Is `var` one of `ModelStructure/InitialUnknowns`? FMI 2.0: outputs with initial approx or
/// calculated, and calculated parameters (this FMU exposes no state derivatives), which is
/// exactly the set fmpy's validation expects.
pub(crate) fn is_initial_unknown<M>(var: &Variable<M>) -> bool {
    (var.causality == Causality::Output
        && matches!(
            var.effective_initial(),
            Some(Initial::Approx | Initial::Calculated)
        ))
        || var.causality == Causality::CalculatedParameter
}

/// `UnitDefinitions`, `LogCategories` and `DefaultExperiment`: the same in the FMI 2.0 and
/// FMI 3.0 descriptions.
pub(crate) fn write_units_categories_experiment(
    x: &mut Xml,
    info: &ModelInfo,
) -> Result<(), DescribeError> {
    if !info.units.is_empty() {
        x.open("UnitDefinitions", &[])?;
        for unit in info.units {
            x.open("Unit", &[("name", unit.name.into())])?;
            let exponents: Vec<(&str, String)> = [
                ("kg", unit.kg),
                ("m", unit.m),
                ("s", unit.s),
                ("rad", unit.rad),
            ]
            .into_iter()
            .filter(|(_, e)| *e != 0)
            .map(|(k, e)| (k, e.to_string()))
            .collect();
            x.empty("BaseUnit", &exponents)?;
            x.close("Unit")?;
        }
        x.close("UnitDefinitions")?;
    }
    x.open("LogCategories", &[])?;
    for c in LogCategory::ALL {
        x.empty(
            "Category",
            &[
                ("name", c.name().into()),
                ("description", c.description().into()),
            ],
        )?;
    }
    x.close("LogCategories")?;
    let (start, stop, step) = info.default_experiment;
    x.empty(
        "DefaultExperiment",
        &[
            ("startTime", format_real(start)),
            ("stopTime", format_real(stop)),
            ("stepSize", format_real(step)),
        ],
    )?;
    Ok(())
}

/// modelDescription.xml for `M`. `Err` when the variable table fails [`check_variables`] or
/// the model cannot be instantiated to read its start values.
pub fn model_description<M: FmuModel>() -> Result<String, DescribeError> {
    check_variables::<M>()?;
    let info = M::INFO;
    let vars = M::VARIABLES;
    let starts = start_values::<M>()?;
    let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
    x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", info.model_name.into()),
            ("guid", guid::<M>().into()),
            ("description", info.description.into()),
            ("generationTool", info.generation_tool.into()),
            ("variableNamingConvention", "flat".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    )?;
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            (
                "canHandleVariableCommunicationStepSize",
                flag(info.can_handle_variable_communication_step_size),
            ),
            ("canInterpolateInputs", flag(false)),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", flag(false)),
            ("canBeInstantiatedOnlyOncePerProcess", flag(false)),
            ("canNotUseMemoryManagementFunctions", flag(true)),
            ("canGetAndSetFMUstate", flag(info.can_get_and_set_fmu_state)),
            ("canSerializeFMUstate", flag(info.can_serialize_fmu_state)),
            ("providesDirectionalDerivative", flag(false)),
        ],
    )?;
    write_units_categories_experiment(&mut x, info)?;
    x.open("ModelVariables", &[])?;
    for (vr, (var, start)) in vars.iter().zip(&starts).enumerate() {
        let mut attrs = vec![
            ("name", var.name.to_string()),
            ("valueReference", vr.to_string()),
        ];
        if !var.description.is_empty() {
            attrs.push(("description", var.description.to_string()));
        }
        attrs.push(("causality", var.causality.xml_name().into()));
        attrs.push(("variability", var.variability.xml_name().into()));
        if let Some(initial) = var.initial {
            attrs.push(("initial", initial.xml_name().into()));
        }
        x.open("ScalarVariable", &attrs)?;
        let mut typed = Vec::new();
        let bound = |v: f64| match var.var_type() {
            VarType::Integer => format!("{}", v as i64),
            _ => format_real(v),
        };
        if let Some(unit) = var.unit {
            typed.push(("unit", unit.to_string()));
        }
        if let Some(min) = var.min.filter(|v| v.is_finite()) {
            typed.push(("min", bound(min)));
        }
        if let Some(max) = var.max.filter(|v| v.is_finite()) {
            typed.push(("max", bound(max)));
        }
        if let Some(start) = start {
            typed.push(("start", start.clone()));
        }
        x.empty(var.var_type().xml_name(), &typed)?;
        x.close("ScalarVariable")?;
    }
    x.close("ModelVariables")?;
    x.open("ModelStructure", &[])?;
    let outputs: Vec<usize> = (0..vars.len())
        .filter(|&i| vars[i].causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        x.open("Outputs", &[])?;
        for i in outputs {
            let mut attrs = vec![("index", (i + 1).to_string())];
            if let Some(names) = vars[i].depends_on {
                let deps = dependency_indices(vars, names);
                let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
                attrs.push(("dependencies", list.join(" ")));
                if !deps.is_empty() {
                    attrs.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
                }
            }
            x.empty("Unknown", &attrs)?;
        }
        x.close("Outputs")?;
    }
    let initial_unknowns: Vec<usize> = (0..vars.len())
        .filter(|&i| is_initial_unknown(&vars[i]))
        .collect();
    if !initial_unknowns.is_empty() {
        // Dependencies left out: "depends on all knowns", which is true enough for an
        // importer and never wrong.
        x.open("InitialUnknowns", &[])?;
        for i in initial_unknowns {
            x.empty("Unknown", &[("index", (i + 1).to_string())])?;
        }
        x.close("InitialUnknowns")?;
    }
    x.close("ModelStructure")?;
    x.close("fmiModelDescription")?;
    let mut text = String::from_utf8(x.0.into_inner()).map_err(|e| DescribeError::Xml {
        message: format!("modelDescription.xml is not UTF-8: {e}"),
    })?;
    text.push('\n');
    Ok(text)
}
