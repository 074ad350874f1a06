//! What FMI 3.0 adds to the values of `../values.rs` (which serves both versions): the
//! getters and setters of types this FMU has no variables of, and the variable dependencies.

use super::instance::Instance;
use super::state_machine::{Call, Fmi3};
use crate::assign::who;
use crate::machine::Machine;
use crate::model::FmuModel;
use crate::status::Status;
use crate::values::{time_vr, unknown, TIME_NAME};
use crate::variables::Causality;
use libc::c_int;

/// The out-arrays of fmi3GetVariableDependencies, `nDependencies` elements each:
/// elementIndicesOfDependent, independents, elementIndicesOfIndependents, dependencyKinds.
pub(crate) type Dependencies<'a> = (
    &'a mut [usize],
    &'a mut [u32],
    &'a mut [usize],
    &'a mut [c_int],
);

/// FMI 3.0's value calls beyond the shared ones, a supertrait of its `AnyInstance`.
pub(crate) trait Fmi3Values {
    /// A getter or setter of a type no variable of this FMU has (Float32, Int8 … UInt64 but
    /// Int32, Binary, Clock): fmi3Error naming the type and the variables asked for.
    fn other_type(&mut self, call: Call, type_name: &str, vr: Option<&[u32]>) -> Status;
    fn dependency_count(&mut self, vr: u32, out: Option<&mut usize>) -> Status;
    fn dependencies(&mut self, vr: u32, out: Result<Dependencies<'_>, &'static str>) -> Status;
}

/// The inputs `vr` depends on directly, as value references, ascending.
fn dependency_list<M: FmuModel>(vr: u32) -> Result<Vec<u32>, String> {
    let table = M::VARIABLES;
    let Some(var) = table.get(vr as usize) else {
        return Err(if vr == time_vr::<M>() {
            format!("\"{TIME_NAME}\" (vr {vr}) is the independent variable; it depends on nothing")
        } else {
            unknown::<Fmi3>(table.len(), vr)
        });
    };
    if var.causality != Causality::Output {
        return Err(format!(
            "{} is a {}; dependencies are declared for outputs only",
            who(var, vr),
            var.causality.xml_name()
        ));
    }
    // Not declared: on every input, which is what modelDescription.xml says by leaving
    // `dependencies` out.
    let list = var.depends_on_inputs(table).unwrap_or_else(|| {
        (0..table.len())
            .filter(|&i| table[i].causality == Causality::Input)
            .collect()
    });
    Ok(list.into_iter().map(|i| i as u32).collect())
}

impl<M: FmuModel> Fmi3Values for Instance<M> {
    fn other_type(&mut self, call: Call, type_name: &str, vr: Option<&[u32]>) -> Status {
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(vr) = vr else {
            return self.fail(call, "valueReferences[] is NULL but nValueReferences > 0");
        };
        let Some(&first) = vr.first() else {
            return Status::Ok;
        };
        let table = M::VARIABLES;
        let what = match table.get(first as usize) {
            Some(var) => format!(
                "{} is a {} variable, not {type_name}",
                who(var, first),
                Fmi3::type_name(var.var_type())
            ),
            None if first == time_vr::<M>() => {
                format!("\"{TIME_NAME}\" (vr {first}) is a Float64 variable, not {type_name}")
            }
            None => unknown::<Fmi3>(table.len(), first),
        };
        self.fail(
            call,
            format_args!("{what}; this FMU has no {type_name} variables"),
        )
    }

    fn dependency_count(&mut self, vr: u32, out: Option<&mut usize>) -> Status {
        let call = Call::GetNumberOfVariableDependencies;
        if !self.enter(call) {
            return Status::Error;
        }
        let Some(out) = out else {
            return self.null(call, "nDependencies");
        };
        match dependency_list::<M>(vr) {
            Ok(list) => {
                *out = list.len();
                Status::Ok
            }
            Err(message) => self.fail(call, message),
        }
    }

    fn dependencies(&mut self, vr: u32, out: Result<Dependencies<'_>, &'static str>) -> Status {
        let call = Call::GetVariableDependencies;
        if !self.enter(call) {
            return Status::Error;
        }
        let (dependent_elements, independents, independent_elements, kinds) = match out {
            Ok(out) => out,
            Err(argument) => return self.null(call, argument),
        };
        let list = match dependency_list::<M>(vr) {
            Ok(list) => list,
            Err(message) => return self.fail(call, message),
        };
        if independents.len() != list.len() {
            return self.fail(
                call,
                format_args!(
                    "nDependencies = {} differs from the {} that \
                     fmi3GetNumberOfVariableDependencies gives for vr {vr}",
                    independents.len(),
                    list.len()
                ),
            );
        }
        for (i, independent) in list.into_iter().enumerate() {
            dependent_elements[i] = 0;
            independents[i] = independent;
            independent_elements[i] = 0;
            kinds[i] = fmi_sys::fmi3::fmi3Dependent;
        }
        Status::Ok
    }
}
