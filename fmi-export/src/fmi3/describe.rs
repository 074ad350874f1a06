//! modelDescription.xml for FMI 3.0, from the same `M::INFO` and `M::VARIABLES` as the FMI 2.0
//! one (`crate::describe`), with the same checks (`crate::table_check`) and writer (`crate::xml`), start values, units and log categories.
//!
//! What differs: every variable is an element named by its type (`<Float64>`, `<Int32>`,
//! `<Boolean>`, `<String>` whose start is a `<Start value=…/>` child); the GUID is the
//! `instantiationToken`; the independent variable `time` is declared (FMI 3.0 requires it),
//! with the value reference one past the table's last row so that every other variable keeps
//! its FMI 2.0 value reference; `ModelStructure` names variables by value reference.

use super::state_machine::Fmi3;
use crate::guid::guid;
use crate::machine::Machine;
use crate::model::FmuModel;
use crate::table_check::check_variables;
use crate::values::{time_vr, TIME_DESCRIPTION, TIME_NAME};
use crate::variables::{Causality, VarType};
use crate::xml::{
    dependency_attributes, flag, is_initial_unknown, start_values, unit_and_bounds,
    variable_attributes, write_units_categories_experiment, DescribeError, Xml,
};

/// The FMI 3.0 modelDescription.xml of `M`. `Err` when the variable table fails
/// [`check_variables`] or the model cannot be instantiated to read its start values.
pub fn model_description<M: FmuModel>() -> Result<String, DescribeError> {
    check_variables::<M>()?;
    let info = M::INFO;
    let vars = M::VARIABLES;
    if vars.iter().any(|v| v.name == TIME_NAME) {
        return Err(DescribeError::Xml {
            message: format!(
                "{}: a variable is named \"{TIME_NAME}\", the name of the independent variable \
                 the FMI 3.0 description adds",
                info.model_identifier
            ),
        });
    }
    let starts = start_values::<M>()?;
    let mut x = Xml::new()?;
    x.open(
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0".into()),
            ("modelName", info.model_name.into()),
            ("instantiationToken", guid::<M>().into()),
            ("description", info.description.into()),
            ("generationTool", info.generation_tool.into()),
            ("variableNamingConvention", "flat".into()),
        ],
    )?;
    x.empty(
        "CoSimulation",
        &[
            ("modelIdentifier", info.model_identifier.into()),
            ("canBeInstantiatedOnlyOncePerProcess", flag(false)),
            ("canGetAndSetFMUState", flag(info.can_get_and_set_fmu_state)),
            ("canSerializeFMUState", flag(info.can_serialize_fmu_state)),
            ("providesDirectionalDerivatives", flag(false)),
            ("providesAdjointDerivatives", flag(false)),
            (
                "canHandleVariableCommunicationStepSize",
                flag(info.can_handle_variable_communication_step_size),
            ),
            ("maxOutputDerivativeOrder", "0".into()),
            ("providesIntermediateUpdate", flag(false)),
            ("mightReturnEarlyFromDoStep", flag(false)),
            ("canReturnEarlyAfterIntermediateUpdate", flag(false)),
            ("hasEventMode", flag(false)),
            ("providesEvaluateDiscreteStates", flag(false)),
        ],
    )?;
    write_units_categories_experiment(&mut x, info)?;
    x.open("ModelVariables", &[])?;
    x.empty(
        "Float64",
        &[
            ("name", TIME_NAME.into()),
            ("valueReference", time_vr::<M>().to_string()),
            ("description", TIME_DESCRIPTION.into()),
            ("causality", "independent".into()),
            ("variability", "continuous".into()),
        ],
    )?;
    for (vr, (var, start)) in vars.iter().zip(&starts).enumerate() {
        let mut attrs = variable_attributes(var, vr);
        unit_and_bounds(var, &mut attrs);
        let element = Fmi3::type_name(var.var_type());
        match (var.var_type(), start) {
            (VarType::String, Some(start)) => {
                x.open(element, &attrs)?;
                x.empty("Start", &[("value", start.clone())])?;
                x.close(element)?;
            }
            (_, start) => {
                if let Some(start) = start {
                    attrs.push(("start", start.clone()));
                }
                x.empty(element, &attrs)?;
            }
        }
    }
    x.close("ModelVariables")?;
    x.open("ModelStructure", &[])?;
    for (vr, var) in vars.iter().enumerate() {
        if var.causality != Causality::Output {
            continue;
        }
        let mut attrs = vec![("valueReference", vr.to_string())];
        dependency_attributes(vars, var, |d| d, &mut attrs);
        x.empty("Output", &attrs)?;
    }
    for (vr, var) in vars.iter().enumerate() {
        if is_initial_unknown(var) {
            x.empty("InitialUnknown", &[("valueReference", vr.to_string())])?;
        }
    }
    x.close("ModelStructure")?;
    x.close("fmiModelDescription")?;
    x.finish()
}
