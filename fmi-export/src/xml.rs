//! What both versions' modelDescription.xml writers share: the writer and its error, the form
//! of a Real, the start values read from a fresh model, and the elements that are the same
//! in FMI 2.0 and FMI 3.0 (`UnitDefinitions`, `LogCategories`, `DefaultExperiment`).
//! Output is deterministic (no timestamp, fixed attribute order) so that rebuilding gives
//! byte-identical archives.

use super::model::{FmuModel, ModelError, ModelInfo};
use super::table_check::VariableProblems;
use super::variables::{Access, Causality, Initial, LogCategory, VarType, Variable};
use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::name::QName;
use quick_xml::Writer;
use std::borrow::Cow;

/// Why modelDescription.xml (or the start values it holds) cannot be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DescribeError {
    /// The table fails [`check_variables`](crate::check_variables).
    #[error("{0}")]
    Variables(#[from] VariableProblems),
    /// The model does not instantiate, so its start values cannot be read.
    #[error("cannot instantiate {model} to read start values: {error}")]
    Instantiate {
        model: &'static str,
        #[source]
        error: ModelError,
    },
    /// The XML could not be written (the writer's or the text's problem, said in `message`).
    #[error("{message}")]
    Xml { message: String },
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
    /// A new document, its XML declaration written.
    pub(crate) fn new() -> Result<Xml, DescribeError> {
        let mut x = Xml(Writer::new_with_indent(Vec::new(), b' ', 2));
        x.event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
        Ok(x)
    }

    /// The document's text, with a final newline.
    pub(crate) fn finish(self) -> Result<String, DescribeError> {
        let mut text = String::from_utf8(self.0.into_inner()).map_err(|e| DescribeError::Xml {
            message: format!("modelDescription.xml is not UTF-8: {e}"),
        })?;
        text.push('\n');
        Ok(text)
    }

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

/// The attributes of a variable both versions write first: its name, value reference,
/// description, causality, variability and initial.
pub(crate) fn variable_attributes<M>(var: &Variable<M>, vr: usize) -> Vec<(&'static str, String)> {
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
    attrs
}

/// The unit and the finite bounds of a variable (an Integer's written as integers).
pub(crate) fn unit_and_bounds<M>(var: &Variable<M>, attrs: &mut Vec<(&'static str, String)>) {
    let bound = |v: f64| match var.var_type() {
        VarType::Integer => format!("{}", v as i64),
        _ => format_real(v),
    };
    if let Some(unit) = var.unit {
        attrs.push(("unit", unit.to_string()));
    }
    if let Some(min) = var.min.filter(|v| v.is_finite()) {
        attrs.push(("min", bound(min)));
    }
    if let Some(max) = var.max.filter(|v| v.is_finite()) {
        attrs.push(("max", bound(max)));
    }
}

/// The `dependencies` (and `dependenciesKind`) of an output that lists them, as the numbers
/// `number` gives the positions (`Variable::depends_on_inputs`) of its inputs.
pub(crate) fn dependency_attributes<M>(
    vars: &[Variable<M>],
    var: &Variable<M>,
    number: impl Fn(usize) -> usize,
    attrs: &mut Vec<(&'static str, String)>,
) {
    if let Some(deps) = var.depends_on_inputs(vars) {
        let list: Vec<String> = deps.iter().map(|&d| number(d).to_string()).collect();
        attrs.push(("dependencies", list.join(" ")));
        if !deps.is_empty() {
            attrs.push(("dependenciesKind", vec!["dependent"; deps.len()].join(" ")));
        }
    }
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
                ("description", c.description(info.events).into()),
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
