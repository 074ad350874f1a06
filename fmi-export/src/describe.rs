//! The FMI 2.0 modelDescription.xml, written from `M::INFO` and `M::VARIABLES` only — the
//! same table the get/set dispatch uses, so the XML cannot drift from the code. The checks
//! (`table_check.rs`), the GUID (`guid.rs`) and the writer both versions share (`xml.rs`) are
//! re-exported here, where the product and the packager look for them.

use super::variables::Causality;
use super::xml::{
    dependency_attributes, flag, is_initial_unknown, start_values, unit_and_bounds,
    variable_attributes, write_units_categories_experiment, Xml,
};

pub use super::documentation::documentation_html;
pub use super::guid::{guid, Guid};
use super::model::FmuModel;
pub use super::table_check::{check_variables, VariableProblems};
pub use super::xml::DescribeError;

/// modelDescription.xml for `M`. `Err` when the variable table fails [`check_variables`] or
/// the model cannot be instantiated to read its start values.
pub fn model_description<M: FmuModel>() -> Result<String, DescribeError> {
    check_variables::<M>()?;
    let info = M::INFO;
    let vars = M::VARIABLES;
    let starts = start_values::<M>()?;
    let mut x = Xml::new()?;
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
        let attrs = variable_attributes(var, vr);
        x.open("ScalarVariable", &attrs)?;
        let mut typed = Vec::new();
        unit_and_bounds(var, &mut typed);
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
            dependency_attributes(vars, &vars[i], |d| d + 1, &mut attrs);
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
    x.finish()
}
