//! The FMI 2.0 modelDescription.xml, written from `M::INFO` and `M::VARIABLES` only — the
//! same table the get/set dispatch uses, so the XML cannot drift from the code. The checks
//! (`table_check.rs`), the GUID (`guid.rs`) and the writer both versions share (`xml.rs`) are
//! re-exported here, where the product and the packager look for them.

use super::variables::{Causality, VarType, Variable};
use super::xml::{
    flag, format_real, is_initial_unknown, start_values, write_units_categories_experiment, Xml,
};
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

pub use super::documentation::documentation_html;
pub use super::guid::{guid, Guid};
use super::model::FmuModel;
pub use super::table_check::{check_variables, Problem, VariableProblems};
pub use super::xml::DescribeError;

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
